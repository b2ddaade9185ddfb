"""uav-track: the Python tooling of the UAV trajectory-tracking FMUs.

* :mod:`uav_track.master`: an FMI Co-Simulation master on fmpy (``Slave``, ``connect_by_name``)
  and the parameter sets of the two FMUs;
* :mod:`uav_track.fly`: the main job, the paper's scenario (``uav-track fly``);
* :mod:`uav_track.identify`: a plant's autopilot identified as controller parameters
  (``uav-track identify``, ``uav-track identify-check``);
* :mod:`uav_track.campaign`: robustness campaigns on Dask (``uav-track campaign run|check|report``);
* :mod:`uav_track.trajectory_curves`: the true curves of the controller's trajectory kinds.

The command line is :mod:`uav_track.cli` (console script ``uav-track``).
"""
