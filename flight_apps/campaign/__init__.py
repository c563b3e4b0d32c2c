"""Monte Carlo campaigns (``flight-campaign``, docs/campaigns.md): dispersed runs of a scenario on
the ROS-free path of the cores, their statistics and report, on a local or existing Dask cluster.

Modules by job: :mod:`~flight_apps.campaign.spec` (campaign files, dispersions, the draws of run
i), :mod:`~flight_apps.campaign.laws` (the controller nodes' laws without ROS),
:mod:`~flight_apps.campaign.offline` (a scenario flown frame by frame on the simulator core),
:mod:`~flight_apps.campaign.apply` (one run: draws into the files, fly, one results row),
:mod:`~flight_apps.campaign.runner` (in process or on Dask, results streamed to a resumable
file), :mod:`~flight_apps.campaign.stats` (pass rates, percentiles, rank correlations),
:mod:`~flight_apps.campaign.report` (CSV, JSON, Markdown, plots),
:mod:`~flight_apps.campaign.export` (a run as a scenario ``fly`` replays),
:mod:`~flight_apps.campaign.cli`.
"""
