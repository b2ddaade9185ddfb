"""Robustness campaigns: the spec (:mod:`.spec`, its factors in :mod:`.factors`, the terms both
share in :mod:`.values`), one run's flight and metrics (:mod:`.run`), the
campaign flown on Dask and its command (:mod:`.runner`, ``uav-track campaign run|check|report``),
the report (:mod:`.report`) and how the worker code reaches a cluster (:mod:`.ship`)."""
