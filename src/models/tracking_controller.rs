//! `TrackingController.fmu`: the augmented backstepping controller with its internal design
//! model ([`crate::control`]) behind the FMI layer. Interface: `docs/interface.md`,
//! TrackingController section.

use serde::{Deserialize, Serialize};

use super::{airframe_from, airframe_range, check_substeps};
use crate::control::compensation::cross::{
    CROSS_DAMPING_RANGE, CROSS_FREQUENCY_RANGE, MAX_CROSS_GAIN,
};
use crate::control::compensation::{
    CrossCoupling, Hold, Warning, COURSE_REFERENCE_AIRSPEED, MAX_ALTITUDE_FEEDBACK,
    MAX_ALTITUDE_INTEGRAL_GAIN, MAX_SECOND_ORDER, MAX_TIME_CONSTANT,
};
use crate::control::controller::horizontal;
use crate::control::trajectory::{
    check_feasibility, feasibility, FigureEight, InputHold, Line, Racetrack, Waypoints, KINDS,
};
use crate::control::{
    Compensation, ControllerConfig, Envelope, Field, Gains, InclinedOrbit, Invalid, Measurement,
    RefPoint, TrackingController, Trajectory, VelocitySource,
};
use crate::fmu::{Context, Model, Values, Variable, Vector3Vars};
use crate::link::MAX_LATENCY;

/// Inputs a master may leave unconnected start as a UAV in level flight at 15 m/s.
const POSITION: [u32; 3] = [
    CtrlVar::PositionNorth as u32,
    CtrlVar::PositionEast as u32,
    CtrlVar::PositionDown as u32,
];

mod config;
pub use config::{controller_config, message, trajectory_from};
use config::{hold_from, trajectory_input};

variables_with_airframe! {
    /// The variables of `TrackingController.fmu`, in value-reference order.
    pub enum CtrlVar in CONTROLLER_VARIABLES, airframe described as "Design-model " {
        PositionNorth = Variable::input("position.north", "m", 0.0, "Measured UAV position eta, north")
            .range(-1e7, 1e7),
        PositionEast = Variable::input("position.east", "m", 0.0, "Measured UAV position eta, east")
            .range(-1e7, 1e7),
        PositionDown = Variable::input("position.down", "m", -100.0, "Measured UAV position eta, down")
            .range(-1e7, 1e7),
        VelocityNorth = Variable::input("velocity.north", "m/s", 15.0,
            "Measured ground velocity eta', north (for delta' = ell (eta' - eta_hat'))").range(-1e3, 1e3),
        VelocityEast = Variable::input("velocity.east", "m/s", 0.0, "Measured ground velocity eta', east")
            .range(-1e3, 1e3),
        VelocityDown = Variable::input("velocity.down", "m/s", 0.0, "Measured ground velocity eta', down")
            .range(-1e3, 1e3),
        WindNorth = Variable::input("wind.north", "m/s", 0.0, "Wind estimate w_c, north").range(-1e2, 1e2),
        WindEast = Variable::input("wind.east", "m/s", 0.0, "Wind estimate w_c, east").range(-1e2, 1e2),
        WindDown = Variable::input("wind.down", "m/s", 0.0, "Wind estimate w_c, down; accepted but not used: the design model flies in the horizontal wind, the autopilot holds altitude against vertical air motion").range(-1e2, 1e2),
        CommandAirspeed = Variable::output("command.airspeed", "m/s", "Airspeed command: design-model airspeed V_hat_a"),
        CommandCourse = Variable::output("command.course", "rad",
            "Course command chi_hat = atan2(V_hat sin psi_hat cos gamma_hat + w_e, V_hat cos psi_hat cos gamma_hat + w_n)"),
        CommandAltitude = Variable::output("command.altitude", "m", "Altitude command: design-model altitude -p_hat_d"),
        ReferenceNorth = Variable::output("reference.north", "m", "Reference eta_d(t) of eq. (16), north"),
        ReferenceEast = Variable::output("reference.east", "m", "Reference eta_d(t), east"),
        ReferenceDown = Variable::output("reference.down", "m", "Reference eta_d(t), down"),
        ModelNorth = Variable::output("model.north", "m", "Design-model position eta_hat, north"),
        ModelEast = Variable::output("model.east", "m", "Design-model position eta_hat, east"),
        ModelDown = Variable::output("model.down", "m", "Design-model position eta_hat, down"),
        ModelAirspeed = Variable::output("model.airspeed", "m/s", "Design-model airspeed V_hat_a"),
        ModelFlightPathAngle = Variable::output("model.flightPathAngle", "rad", "Design-model flight-path angle gamma_hat_a"),
        ModelHeading = Variable::output("model.heading", "rad", "Design-model heading psi_hat"),
        ModelRoll = Variable::output("model.roll", "rad", "Design-model roll phi_hat"),
        ModelVelocityNorth = Variable::output("model.velocity.north", "m/s", "Design-model ground velocity eta_hat' = f1 + w_c + delta (the commands fly f1 + w_c), north"),
        ModelVelocityEast = Variable::output("model.velocity.east", "m/s", "Design-model ground velocity, east"),
        ModelVelocityDown = Variable::output("model.velocity.down", "m/s", "Design-model ground velocity, down"),
        ModelThrust = Variable::output("model.thrust", "N", "Design-model input u_tau (eq. 6)"),
        ModelLoadFactor = Variable::output("model.loadFactor", "1", "Design-model input u_n (eq. 6)"),
        ModelRollRate = Variable::output("model.rollRate", "rad/s", "Design-model input u_phi (eq. 7)"),
        ErrorTracking = Variable::output("error.tracking", "m", "Tracking error |eta - eta_d|")
            .depends_on(&POSITION),
        ErrorModel = Variable::output("error.model", "m", "Design-model error |eta_hat - eta_d| (Lemma 1)"),
        ErrorObserver = Variable::output("error.observer", "m", "Observer error |eta - eta_hat| (Theorem 1, bound N/ell)")
            .depends_on(&POSITION),
        Lyapunov = Variable::output("lyapunov", "1", "V3 of Lemma 1 (eq. 11) on the design model"),
        Saturated = Variable::output("saturated", "", "A flight-envelope limit of the design model is active").boolean(),
        K1 = Variable::parameter("k1", "1/s", 0.2, "Backstepping gain k1 > 0")
            .range(0.0, 1e3),
        K2 = Variable::parameter("k2", "1/s", 1.0, "Backstepping gain k2 > 0")
            .range(0.0, 1e3),
        K3 = Variable::parameter("k3", "1/s", 10.0, "Backstepping gain k3 > 0")
            .range(0.0, 1e3),
        Ell = Variable::parameter("ell", "1/s", 0.1,
            "Pull of the design model toward the measured position, delta = ell (eta - eta_hat); 0 = Lemma 1 alone")
            .range(0.0, 1e3),
        TrajectoryRadius = Variable::parameter("trajectory.radius", "m", 200.0, "Orbit radius R")
            .range(0.0, 1e6),
        TrajectoryGroundSpeed = Variable::parameter("trajectory.groundSpeed", "m/s", 15.0, "Ground speed V_g; omega0 = V_g/R")
            .range(0.0, 1e3),
        TrajectoryAltitude = Variable::parameter("trajectory.altitude", "m", 100.0, "Mean altitude h0")
            .range(-1e5, 1e5),
        TrajectoryAltitudeAmplitude = Variable::parameter("trajectory.altitudeAmplitude", "m", 5.0, "Altitude amplitude h_c")
            .range(-1e4, 1e4),
        TrajectoryCenterNorth = Variable::parameter("trajectory.centerNorth", "m", 0.0, "Orbit centre, north")
            .range(-1e7, 1e7),
        TrajectoryCenterEast = Variable::parameter("trajectory.centerEast", "m", 0.0, "Orbit centre, east")
            .range(-1e7, 1e7),
        TrajectoryBlendTime = Variable::parameter("trajectory.blendTime", "s", 60.0,
            "The initial offset to the orbit is faded out of the reference over this time (C3 blend); 0 = off")
            .range(0.0, 1e6),
        TrajectoryKind = Variable::parameter("trajectory.kind", "", 0.0,
            "Which trajectory eta_d(t) to fly: inclinedOrbit (eq. 16), line, racetrack, figureEight, file (timed waypoints), input (the trajectory.position/velocity/acceleration/jerk inputs)")
            .string("inclinedOrbit"),
        TrajectoryClockwise = Variable::parameter("trajectory.clockwise", "", 0.0,
            "inclinedOrbit, racetrack: fly clockwise seen from above (the paper's orbit is counter-clockwise); figureEight: mirrored")
            .boolean(),
        TrajectoryCourse = Variable::parameter("trajectory.course", "rad", 0.0,
            "line: course over ground; racetrack: course of the first straight; figureEight: direction of the long axis (0 = north)")
            .range(-std::f64::consts::TAU, std::f64::consts::TAU),
        TrajectoryClimbRate = Variable::parameter("trajectory.climbRate", "m/s", 0.0, "line: climb rate (negative: descent)")
            .range(-100.0, 100.0),
        TrajectoryLength = Variable::parameter("trajectory.length", "m", 1200.0,
            "racetrack: length of each straight; figureEight: extent along trajectory.course")
            .range(0.0, 1e6),
        TrajectoryWidth = Variable::parameter("trajectory.width", "m", 600.0,
            "racetrack: distance between the straights; figureEight: extent across")
            .range(0.0, 1e6),
        TrajectoryPeriod = Variable::parameter("trajectory.period", "s", 230.0, "figureEight: time for the whole figure")
            .range(0.0, 1e7),
        TrajectoryFile = Variable::parameter("trajectory.file", "", 0.0,
            "file: CSV with header time,north,east,altitude (s, m, m, m); a relative path is looked up in the FMU's resources/ folder, then the working directory; file:// URIs accepted")
            .string(""),
        TrajectoryLoop = Variable::parameter("trajectory.loop", "", 0.0,
            "file: repeat the waypoints (the last row must return to the first point); false: a straight line at the last velocity after the last row")
            .boolean(),
        TrajectoryAllowInfeasible = Variable::parameter("trajectory.allowInfeasible", "", 0.0,
            "Fly a trajectory that fails the envelope check at fmi2ExitInitializationMode (a warning instead of an error)")
            .boolean(),
        TrajectoryPositionNorth = Variable::input("trajectory.position.north", "m", 0.0, "input: eta_d, north").range(-1e7, 1e7),
        TrajectoryPositionEast = Variable::input("trajectory.position.east", "m", 0.0, "input: eta_d, east").range(-1e7, 1e7),
        TrajectoryPositionDown = Variable::input("trajectory.position.down", "m", -100.0, "input: eta_d, down").range(-1e7, 1e7),
        TrajectoryVelocityNorth = Variable::input("trajectory.velocity.north", "m/s", 0.0, "input: eta_d', north").range(-1e3, 1e3),
        TrajectoryVelocityEast = Variable::input("trajectory.velocity.east", "m/s", 0.0, "input: eta_d', east").range(-1e3, 1e3),
        TrajectoryVelocityDown = Variable::input("trajectory.velocity.down", "m/s", 0.0, "input: eta_d', down").range(-1e3, 1e3),
        TrajectoryAccelerationNorth = Variable::input("trajectory.acceleration.north", "m/s2", 0.0, "input: eta_d'', north").range(-1e3, 1e3),
        TrajectoryAccelerationEast = Variable::input("trajectory.acceleration.east", "m/s2", 0.0, "input: eta_d'', east").range(-1e3, 1e3),
        TrajectoryAccelerationDown = Variable::input("trajectory.acceleration.down", "m/s2", 0.0, "input: eta_d'', down").range(-1e3, 1e3),
        TrajectoryJerkNorth = Variable::input("trajectory.jerk.north", "m/s3", 0.0, "input: eta_d''', north").range(-1e4, 1e4),
        TrajectoryJerkEast = Variable::input("trajectory.jerk.east", "m/s3", 0.0, "input: eta_d''', east").range(-1e4, 1e4),
        TrajectoryJerkDown = Variable::input("trajectory.jerk.down", "m/s3", 0.0, "input: eta_d''', down").range(-1e4, 1e4),
        TrajectoryFeasibilityMargin = Variable::output("trajectory.feasibilityMargin", "1",
            "Smallest relative margin (limit - need)/limit of the trajectory to the envelope (airspeed, flight-path angle, bank, load factor, stall, thrust) in the declared wind, sampled at fmi2ExitInitializationMode; negative: infeasible. input: the running minimum over the samples received"),
        TrajectoryFeasibilityMarginTime = Variable::output("trajectory.feasibilityMarginTime", "s",
            "When the smallest margin occurs"),
        EnvelopeMinAirspeed = Variable::parameter("envelope.minAirspeed", "m/s", 10.0, "Lowest design-model airspeed")
            .range(0.0, 1e3),
        EnvelopeMaxAirspeed = Variable::parameter("envelope.maxAirspeed", "m/s", 25.0, "Highest design-model airspeed")
            .range(0.0, 1e3),
        EnvelopeMaxRoll = Variable::parameter("envelope.maxRoll", "rad", std::f64::consts::FRAC_PI_4, "Largest design-model |roll| (45 deg)")
            .range(0.0, std::f64::consts::FRAC_PI_2),
        EnvelopeMaxFlightPathAngle = Variable::parameter("envelope.maxFlightPathAngle", "rad", std::f64::consts::PI / 12.0,
            "Largest design-model |flight-path angle| (15 deg)")
            .range(0.0, std::f64::consts::FRAC_PI_2),
        EnvelopeMinLoadFactor = Variable::parameter("envelope.minLoadFactor", "1", 0.5, "Lowest design-model load factor")
            .range(0.0, 100.0),
        EnvelopeMaxLoadFactor = Variable::parameter("envelope.maxLoadFactor", "1", 3.0,
            "Highest design-model load factor (also limited by stall)")
            .range(0.0, 100.0),
        EnvelopeMaxRollRate = Variable::parameter("envelope.maxRollRate", "rad/s", 1.0, "Largest design-model |roll rate|")
            .range(0.0, 100.0),
        UseVelocityInput = Variable::parameter("useVelocityInput", "", 1.0,
            "delta' from the velocity.* inputs (true) or from successive position samples (false, for plants without velocity)")
            .boolean(),
        IntegrationStep = Variable::parameter("integration.step", "s", crate::control::controller::DEFAULT_STEP,
            "Fixed RK4 step of the design model inside each communication step")
            .range(1e-4, 1.0),
        LinkLatency = Variable::parameter("link.latency", "s", 0.0,
            "Transport delay of the commands to compensate: the design model runs this far ahead and the observer compares with it as it was this long ago; 0 = none")
            .range(0.0, MAX_LATENCY),
        AutopilotAirspeedTimeConstant = Variable::parameter("autopilot.airspeedTimeConstant", "s", 0.0,
            "First-order lag of the autopilot's airspeed channel, led by V_c = V_hat + T V_hat'; 0 = none")
            .range(0.0, MAX_TIME_CONSTANT),
        AutopilotCourseTimeConstant = Variable::parameter("autopilot.courseTimeConstant", "s", 0.0,
            "First-order lag of the autopilot's course channel, led by chi_c = chi_hat + T chi_hat' (or T psi_hat' in heading-rate form); 0 = none")
            .range(0.0, MAX_TIME_CONSTANT),
        AutopilotAltitudeTimeConstant = Variable::parameter("autopilot.altitudeTimeConstant", "s", 0.0,
            "First-order lag of the autopilot's altitude channel, led by h_c = h_hat + T h_hat'; 0 = none")
            .range(0.0, MAX_TIME_CONSTANT),
        AutopilotHeadingRateForm = Variable::parameter("autopilot.headingRateForm", "", 0.0,
            "The course lag acts on the heading: the autopilot banks in proportion to the course error and turns at psi' = (g/V) tan(bank), as general-aviation autopilots do")
            .boolean(),
        AutopilotCourseReferenceAirspeed = Variable::parameter("autopilot.courseReferenceAirspeed", "m/s",
            COURSE_REFERENCE_AIRSPEED,
            "Heading-rate form: the airspeed V at which autopilot.courseTimeConstant T holds (bank per course error K = V/(g T))")
            .range(1e-3, 1e3),
        AutopilotEstimateLag = Variable::parameter("autopilot.estimateLag", "", 0.0,
            "Estimate the three channel time constants online from the commands sent and the measured velocity and altitude, and lead with the estimates (and the airspeed command's effect on the altitude: autopilot.estimateAirspeedToAltitude)")
            .boolean(),
        EstimateAirspeedTimeConstant = Variable::output("estimate.airspeedTimeConstant", "s",
            "Airspeed time constant the commands are led with now (told, or estimated with autopilot.estimateLag)"),
        EstimateCourseTimeConstant = Variable::output("estimate.courseTimeConstant", "s",
            "Course time constant the commands are led with now"),
        EstimateAltitudeTimeConstant = Variable::output("estimate.altitudeTimeConstant", "s",
            "Altitude time constant the commands are led with now"),
        LinkHold = Variable::parameter("link.hold", "", 0.0,
            "When the plant flies the commands sent at a communication point, compensated as the link's sample-and-hold: off (the paper's law), nextStep (held over the coming step: parallel/Jacobi masters such as libcosim and SSP runners, a real link; the model runs h/2 further ahead), sameStep (held over the step that ends there: Gauss-Seidel masters that step the controller first; the commands are the model's at the middle of the step)")
            .string("off"),
        SaturationBits = Variable::output("saturation", "",
            "Which limits acted in the last step, a bit set (0 = none; saturated = saturation > 0): 1 airspeed, 2 flightPathAngle, 4 roll, 8 rollRate, 16 loadFactor, 32 thrust, 64 singularity guard, 128 invalid input replaced, 256 a latency/lag compensation cut")
            .int32(),
        AutopilotAirspeedSecondOrderLead = Variable::parameter("autopilot.airspeedSecondOrderLead", "s2", 0.0,
            "T2 of a second-order airspeed lead V_c = V_hat + T V_hat' + T2 V_r'' (T = autopilot.airspeedTimeConstant or its estimate, V_r'' the tracked reference's airspeed acceleration): the inverse of 1/(1 + T s + T2 s^2), or of any channel at the orbit's frequency w when T and T2 match its response there; 0 = first order")
            .range(-MAX_SECOND_ORDER, MAX_SECOND_ORDER),
        AutopilotCourseSecondOrderLead = Variable::parameter("autopilot.courseSecondOrderLead", "s2", 0.0,
            "T2 of a second-order course lead chi_c = chi_hat + (first-order lead) + T2 chi_r'' (the tracked reference's ground-track acceleration); 0 = first order")
            .range(-MAX_SECOND_ORDER, MAX_SECOND_ORDER),
        AutopilotAltitudeSecondOrderLead = Variable::parameter("autopilot.altitudeSecondOrderLead", "s2", 0.0,
            "T2 of a second-order altitude lead h_c = h_hat + T h_hat' + T2 h_r'' (h_r'' of the tracked reference); 0 = first order")
            .range(-MAX_SECOND_ORDER, MAX_SECOND_ORDER),
        AutopilotAltitudeFeedback = Variable::parameter("autopilot.altitudeFeedback", "1", 0.0,
            "Gain k of an outer loop around the autopilot's altitude hold: the altitude command is corrected by k (h_hat - h), the design model's altitude (as the aircraft flies it, link.latency ago) minus the measured one; 0 = none (the paper's open-loop altitude command)")
            .range(0.0, MAX_ALTITUDE_FEEDBACK),
        AutopilotAltitudeIntegralGain = Variable::parameter("autopilot.altitudeIntegralGain", "1/s", 0.0,
            "Gain k_I of an integral outer loop around the autopilot's altitude hold: the altitude command is corrected by k_I times the integral of (h_hat - h), held within +-50 m; for an altitude hold that drifts by itself (docs/autopilot-compensation.md (C13)); 0 = none")
            .range(0.0, MAX_ALTITUDE_INTEGRAL_GAIN),
        AutopilotAirspeedToAltitudeGain = Variable::parameter("autopilot.airspeedToAltitudeGain", "s", 0.0,
            "Peak gain G_p (m of altitude per m/s of airspeed command) of the airspeed command's effect on the altitude, C(s) = G_p 2 zeta w s/(s^2 + 2 zeta w s + w^2) (the aircraft climbs as its airspeed command rises: throttle against a weak altitude hold); the altitude command is corrected by -C(s) V_c, held within +-50 m (docs/autopilot-compensation.md (C14)); 0 = none")
            .range(-MAX_CROSS_GAIN, MAX_CROSS_GAIN),
        AutopilotAirspeedToAltitudeFrequency = Variable::parameter("autopilot.airspeedToAltitudeFrequency", "rad/s",
            CrossCoupling::NONE.frequency,
            "Natural frequency w of C(s), where its gain is G_p")
            .range(CROSS_FREQUENCY_RANGE.0, CROSS_FREQUENCY_RANGE.1),
        AutopilotAirspeedToAltitudeDamping = Variable::parameter("autopilot.airspeedToAltitudeDamping", "1",
            CrossCoupling::NONE.damping,
            "Damping ratio zeta of C(s)")
            .range(CROSS_DAMPING_RANGE.0, CROSS_DAMPING_RANGE.1),
        AutopilotEstimateAirspeedToAltitude = Variable::parameter("autopilot.estimateAirspeedToAltitude", "", 1.0,
            "With autopilot.estimateLag and autopilot.airspeedToAltitudeGain 0: estimate the gain G_p of C(s) online too (its frequency and damping as given) and correct the altitude command with it once it is at least 1 m per m/s; false = the lags only")
            .boolean(),
        EstimateAirspeedToAltitudeGain = Variable::output("estimate.airspeedToAltitudeGain", "s",
            "G_p of C(s) the altitude command is corrected with now (told, or estimated with autopilot.estimateLag when autopilot.airspeedToAltitudeGain is 0; 0 = none)"),
    }
}

/// The controller as the FMI layer sees it.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TrackingControllerFmu {
    controller: TrackingController,
    /// Smallest envelope margin of the trajectory and when (see `trajectory.feasibilityMargin`).
    margin: (f64, f64),
    /// The design model is started again from the measurement at the first step, so that
    /// masters that set inputs only after initialization (libcosim) start it in the same place.
    has_stepped: bool,
}

fn measurement(values: &Values) -> Measurement {
    Measurement {
        position: values.get3(&CtrlVar::POSITION),
        velocity: values.get3(&CtrlVar::VELOCITY),
        wind: values.get3(&CtrlVar::WIND),
    }
}

impl Model for TrackingControllerFmu {
    const MODEL_IDENTIFIER: &'static str = "TrackingController";
    const DESCRIPTION: &'static str =
        "Trajectory-tracking backstepping controller with an autopilot \
        in the loop (Sun, Beard and Pack): integrates its design model, pulled toward the measured \
        position, and commands its airspeed, course and altitude";
    const VARIABLES: &'static [Variable] = CONTROLLER_VARIABLES;
    const DEFAULT_EXPERIMENT: (f64, f64, f64) = (0.0, 300.0, 0.2);

    fn new(values: &Values, start_time: f64) -> Result<Self, String> {
        Self::new_in(
            values,
            &mut Context {
                start_time,
                ..Context::default()
            },
        )
    }

    /// Builds the trajectory (reading a waypoint file), then checks it against the envelope in
    /// the declared wind over [startTime, stopTime] (one period, or the file, without a stop
    /// time): an infeasible one is refused naming when, which limit and by how much, unless
    /// `trajectory.allowInfeasible` (then it is a warning).
    fn new_in(values: &Values, context: &mut Context) -> Result<Self, String> {
        let start_time = context.start_time;
        let mut config = controller_config(values);
        config.compensation.hold = hold_from(values)?;
        config.trajectory = trajectory_from(values, context.resources)?;
        config.validate().map_err(|e| message(&e))?;
        let mut controller = TrackingController::new(&config)?;
        let measured = measurement(values);
        controller.hold_trajectory_input(start_time, &trajectory_input(values));
        controller.start(start_time, &measured);
        let wind = horizontal(&measured.wind);
        let (env, airframe) = (&config.envelope, &config.airframe);
        let trajectory = &controller.config().trajectory;
        let result = match (trajectory, trajectory.check_span(start_time)) {
            (Trajectory::Input(hold), _) => {
                let (m, _) = feasibility::instant(hold, env, airframe, &wind, start_time);
                (m, start_time, None)
            }
            (t, span) => {
                let span = span.unwrap_or(1.0);
                let end = match context.stop_time {
                    Some(stop) => stop.min(start_time + span),
                    None => start_time + span,
                };
                let f = check_feasibility(t, env, airframe, &wind, start_time, end);
                (f.margin, f.margin_time, f.violation)
            }
        };
        if let Some(violation) = result.2.as_ref().map(message) {
            if values.get_bool(CtrlVar::TrajectoryAllowInfeasible) {
                context.warnings.push(format!(
                    "{violation}; flying it because trajectory.allowInfeasible = true: the \
                     envelope limits the design model and the tracking error grows there"
                ));
            } else {
                return Err(format!(
                    "trajectory.kind = {:?} is not flyable: {violation} (set \
                     trajectory.allowInfeasible = true to fly it anyway)",
                    trajectory.kind()
                ));
            }
        }
        Ok(TrackingControllerFmu {
            controller,
            margin: (result.0, result.1),
            has_stepped: false,
        })
    }

    fn do_step(&mut self, values: &Values, time: f64, step: f64) -> Result<(), String> {
        check_substeps(
            step,
            values.get(CtrlVar::IntegrationStep),
            "the design model's RK4 (integration.step)",
        )?;
        let measured = measurement(values);
        if let Trajectory::Input(_) = self.controller.config().trajectory {
            let sample = trajectory_input(values);
            self.controller.hold_trajectory_input(time, &sample);
            let config = self.controller.config();
            let (m, _) = feasibility::instant(
                &InputHold::new(time, &sample),
                &config.envelope,
                &config.airframe,
                &horizontal(&measured.wind),
                time,
            );
            if m < self.margin.0 {
                self.margin = (m, time);
            }
        }
        if !self.has_stepped {
            self.controller.start(time, &measured);
            self.has_stepped = true;
        }
        self.controller.advance(time, step, &measured);
        Ok(())
    }

    fn check_restored(&self) -> Result<(), String> {
        self.controller.check_consistency()
    }

    fn take_warning(&mut self) -> Option<&'static str> {
        Some(match self.controller.take_warning()? {
            Warning::CompensationCut => {
                "a latency/autopilot-lag compensation hit a limit (airspeed envelope, course lead \
                 of 90 deg or the altitude lead's climb limit): the commands are not fully led \
                 and 'saturated' is true while it lasts"
            }
            Warning::DelayMargin => {
                "ell * link.latency > 1/e: the observer bound N/ell of Theorem 1 no longer holds \
                 with this latency (the error loop oscillates; unstable at pi/2), see \
                 docs/autopilot-compensation.md (C4)"
            }
            Warning::EstimateClipped => {
                "autopilot.estimateLag: a fitted channel time constant exceeds 30 s and is \
                 clipped (the commands are led with 30 s; 'saturated' is true while it lasts): \
                 the lag model does not fit this autopilot, see docs/autopilot-compensation.md \
                 section 3"
            }
        })
    }

    fn calculate_outputs(&self, values: &mut Values) {
        use CtrlVar::*;
        let o = self.controller.outputs(&measurement(values));
        values.set3(&CtrlVar::REFERENCE, &o.reference);
        values.set3(&CtrlVar::MODEL_POSITION, &o.model_position);
        values.set3(&CtrlVar::MODEL_VELOCITY, &o.model_velocity);
        values.set3(&CtrlVar::ESTIMATED_TIME_CONSTANTS, &o.time_constants);
        for (var, value) in [
            (CommandAirspeed, o.command_airspeed),
            (EstimateAirspeedToAltitudeGain, o.airspeed_to_altitude_gain),
            (CommandCourse, o.command_course),
            (CommandAltitude, o.command_altitude),
            (ModelAirspeed, o.model_airspeed),
            (ModelFlightPathAngle, o.model_flight_path_angle),
            (ModelHeading, o.model_heading),
            (ModelRoll, o.model_roll),
            (ModelThrust, o.thrust),
            (ModelLoadFactor, o.load_factor),
            (ModelRollRate, o.roll_rate),
            (ErrorTracking, o.error_tracking),
            (ErrorModel, o.error_model),
            (ErrorObserver, o.error_observer),
            (Lyapunov, o.lyapunov),
        ] {
            values.set(var, value);
        }
        values.set_bool(Saturated, o.saturated);
        values.set(SaturationBits, f64::from(o.saturation.0));
        // The margin is finite unless the trajectory has no flight condition at all.
        let margin = if self.margin.0.is_finite() {
            self.margin.0.clamp(-1e9, 1e9)
        } else {
            -1e9
        };
        values.set(TrajectoryFeasibilityMargin, margin);
        values.set(TrajectoryFeasibilityMarginTime, self.margin.1);
    }
}

impl TrackingControllerFmu {
    /// The wrapped controller, for tests.
    pub fn controller(&self) -> &TrackingController {
        &self.controller
    }
}

/// The 3-vector groups of the controller's variables, each component by name.
impl CtrlVar {
    const POSITION: Vector3Vars<CtrlVar> = Vector3Vars([
        CtrlVar::PositionNorth,
        CtrlVar::PositionEast,
        CtrlVar::PositionDown,
    ]);
    const VELOCITY: Vector3Vars<CtrlVar> = Vector3Vars([
        CtrlVar::VelocityNorth,
        CtrlVar::VelocityEast,
        CtrlVar::VelocityDown,
    ]);
    const WIND: Vector3Vars<CtrlVar> =
        Vector3Vars([CtrlVar::WindNorth, CtrlVar::WindEast, CtrlVar::WindDown]);
    const REFERENCE: Vector3Vars<CtrlVar> = Vector3Vars([
        CtrlVar::ReferenceNorth,
        CtrlVar::ReferenceEast,
        CtrlVar::ReferenceDown,
    ]);
    const MODEL_POSITION: Vector3Vars<CtrlVar> =
        Vector3Vars([CtrlVar::ModelNorth, CtrlVar::ModelEast, CtrlVar::ModelDown]);
    const MODEL_VELOCITY: Vector3Vars<CtrlVar> = Vector3Vars([
        CtrlVar::ModelVelocityNorth,
        CtrlVar::ModelVelocityEast,
        CtrlVar::ModelVelocityDown,
    ]);
    const TRAJECTORY_POSITION: Vector3Vars<CtrlVar> = Vector3Vars([
        CtrlVar::TrajectoryPositionNorth,
        CtrlVar::TrajectoryPositionEast,
        CtrlVar::TrajectoryPositionDown,
    ]);
    const TRAJECTORY_VELOCITY: Vector3Vars<CtrlVar> = Vector3Vars([
        CtrlVar::TrajectoryVelocityNorth,
        CtrlVar::TrajectoryVelocityEast,
        CtrlVar::TrajectoryVelocityDown,
    ]);
    const TRAJECTORY_ACCELERATION: Vector3Vars<CtrlVar> = Vector3Vars([
        CtrlVar::TrajectoryAccelerationNorth,
        CtrlVar::TrajectoryAccelerationEast,
        CtrlVar::TrajectoryAccelerationDown,
    ]);
    const TRAJECTORY_JERK: Vector3Vars<CtrlVar> = Vector3Vars([
        CtrlVar::TrajectoryJerkNorth,
        CtrlVar::TrajectoryJerkEast,
        CtrlVar::TrajectoryJerkDown,
    ]);
    /// Time constants (airspeed, course, altitude) of the lag estimate.
    const ESTIMATED_TIME_CONSTANTS: Vector3Vars<CtrlVar> = Vector3Vars([
        CtrlVar::EstimateAirspeedTimeConstant,
        CtrlVar::EstimateCourseTimeConstant,
        CtrlVar::EstimateAltitudeTimeConstant,
    ]);
}

#[cfg(test)]
mod group_tests {
    use super::*;

    #[test]
    fn vector_groups_name_their_components() {
        use crate::models::assert_group;
        let t = CONTROLLER_VARIABLES;
        for (g, prefix) in [
            (CtrlVar::POSITION, "position"),
            (CtrlVar::VELOCITY, "velocity"),
            (CtrlVar::WIND, "wind"),
            (CtrlVar::REFERENCE, "reference"),
            (CtrlVar::MODEL_POSITION, "model"),
            (CtrlVar::MODEL_VELOCITY, "model.velocity"),
            (CtrlVar::TRAJECTORY_POSITION, "trajectory.position"),
            (CtrlVar::TRAJECTORY_VELOCITY, "trajectory.velocity"),
            (CtrlVar::TRAJECTORY_ACCELERATION, "trajectory.acceleration"),
            (CtrlVar::TRAJECTORY_JERK, "trajectory.jerk"),
        ] {
            let n = ["north", "east", "down"].map(|a| format!("{prefix}.{a}"));
            assert_group(t, &g, [&n[0], &n[1], &n[2]]);
        }
        assert_group(
            t,
            &CtrlVar::ESTIMATED_TIME_CONSTANTS,
            [
                "estimate.airspeedTimeConstant",
                "estimate.courseTimeConstant",
                "estimate.altitudeTimeConstant",
            ],
        );
    }
}
