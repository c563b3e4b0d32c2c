"""flight_apps: the applications, layer 4 of the table in docs/ARCHITECTURE.md (they may import
every layer below): ``fly`` (:mod:`flight_apps.fly`), the demo (:mod:`flight_apps.demo`),
validation of the configuration files (``python -m flight_apps.validate``) and the
``flight-analyze`` command line (:mod:`flight_apps.analyze`)."""
