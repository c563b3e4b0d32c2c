"""Linear analysis tools: named linear models, modes and their approximations, transfer functions,
step information, static stability, plots, bag analysis (the ``flight-analyze`` command line that
drives them is :mod:`flight_apps.analyze`).

Pure numpy/scipy/python-control; no ROS imports.
"""
