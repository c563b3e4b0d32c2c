"""Linear analysis tools: named linear models, modes and their approximations, transfer functions,
step information, static stability, plots and the ``flight-analyze`` command line.

Pure numpy/scipy/python-control; no ROS imports.
"""
