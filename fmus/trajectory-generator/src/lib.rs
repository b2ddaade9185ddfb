//! The exported FMI 2.0 and FMI 3.0 Co-Simulation functions of `TrajectoryGeneratorFmu`; everything else is in the library.

uav_track_fmu::export_fmi2!(uav_track_fmu::models::TrajectoryGeneratorFmu);
uav_track_fmu::export_fmi3!(uav_track_fmu::models::TrajectoryGeneratorFmu);
