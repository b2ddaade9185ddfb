//! A native FMI 2.0 / 3.0 Co-Simulation master for the closed loop of a plant FMU and a
//! controller FMU: uav_track.master's `connect_by_name` and uav_track.campaign.run's `fly`
//! (the flight and its metrics), without a Python call per FMI call, bit for bit the same
//! results on our FMUs. `uav-track-master --serve` flies JSON-lines flight specs from stdin
//! (uav_track.native_master drives it from the Dask workers).

pub mod campaign;
pub mod description;
pub mod flight;
pub mod fmi;
pub mod metrics;
pub mod serve;
pub mod value;
