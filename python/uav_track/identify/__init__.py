"""A plant FMU's autopilot identified as TrackingController parameters: the flights
(:mod:`.experiments`), the fits (:mod:`.fits`), the parameter set written (:mod:`.write`), the
command (:mod:`.autopilot`, ``uav-track identify``) and its check flight (:mod:`.check`,
``uav-track identify-check``)."""
