//! What every plant has around its airframe, and the logic that goes with it, once
//! (`docs/interface.md`: every plant has the same `environment.*`, `initial.*` and
//! `link.latency`): the steady wind with the Dryden gusts on top, the command link, the internal
//! step and the clock ([`Surroundings`]), the checks of those parameters
//! ([`validate_shared`]), and the loop that cuts a communication step into internal steps and
//! passes the commands through the link ([`advance`]). A plant supplies its airframe's
//! internal step ([`Substep`]); [`crate::plant::UavPlant`] and
//! [`crate::plant6dof::Plant6Dof`] are two.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::turbulence::{DrydenTurbulence, TurbulenceConfig};
use super::{
    validate_link_latency, validate_steady_wind, CommandLink, Commands, Field, InitialState,
    Invalid,
};

/// Checks the parameters every plant has; the message names the FMU parameter. The initial
/// airspeed is checked against the plant's own `airspeed_range` (m/s); whether the airframe can
/// fly it (stall, thrust, trim) is the plant's own check.
pub fn validate_shared(
    steady_wind: &Vector3<f64>,
    turbulence: Option<&TurbulenceConfig>,
    initial: &InitialState,
    airspeed_range: (f64, f64),
    link_latency: f64,
) -> Result<(), Invalid> {
    validate_steady_wind(steady_wind)?;
    if let Some(t) = turbulence {
        t.validate()?;
    }
    initial.validate_position_and_heading()?;
    let (vmin, vmax) = airspeed_range;
    if !(initial.airspeed.is_finite() && (vmin..=vmax).contains(&initial.airspeed)) {
        return Err(Invalid::new(
            Field::InitialAirspeed,
            format!(" must be in [{vmin}, {vmax}] m/s, got {}", initial.airspeed),
        ));
    }
    validate_link_latency(link_latency)
}

/// The air a plant flies in, its command link and its clock.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Surroundings {
    /// Steady wind (w_n, w_e, w_d), NED, m/s.
    steady_wind: Vector3<f64>,
    turbulence: Option<DrydenTurbulence>,
    /// The command link (a delay of 0 samples when `link.latency` = 0, then bypassed).
    link: CommandLink,
    /// Internal fixed step h, s: the autopilot's rate and the link's sample time.
    step: f64,
    time: f64,
}

impl Surroundings {
    /// At time 0, the link d = round(τ/h) samples long ([`crate::plant::PlantConfig::link_latency`])
    /// and full of `hold`, the commands the autopilot flies until the first one has crossed it.
    pub fn new(
        steady_wind: Vector3<f64>,
        turbulence: Option<&TurbulenceConfig>,
        step: f64,
        link_latency: f64,
        hold: Commands,
    ) -> Result<Self, Invalid> {
        let delay = CommandLink::samples_for(Field::LinkLatency, link_latency, step)?;
        Ok(Self {
            steady_wind,
            turbulence: turbulence.map(DrydenTurbulence::new),
            link: CommandLink::new(delay, hold)
                .map_err(|why| Invalid::new(Field::LinkLatency, format!(": {why}")))?,
            step,
            time: 0.0,
        })
    }

    /// Makes `other` these surroundings from now on, copying the command link's live samples
    /// only ([`CommandLink::copy_live_to`]): the plants' cheap rollback copy.
    pub fn copy_to(&self, other: &mut Self) {
        let Self {
            steady_wind,
            turbulence,
            link,
            step,
            time,
        } = self;
        other.steady_wind = *steady_wind;
        other.turbulence.clone_from(turbulence);
        link.copy_live_to(&mut other.link);
        other.step = *step;
        other.time = *time;
    }

    /// Fills the link with `hold` again (a plant's trim commands, known once it exists).
    pub fn hold(&mut self, hold: Commands) -> Result<(), String> {
        self.link = CommandLink::new(self.link.delay(), hold)?;
        Ok(())
    }

    /// The transport delay of the commands in internal steps, d = round(τ/h).
    pub fn link_delay_steps(&self) -> usize {
        self.link.delay()
    }

    /// The internal step h, s.
    pub fn step(&self) -> f64 {
        self.step
    }

    /// Simulated time since the plant was made, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The steady wind, NED, m/s.
    pub fn steady_wind(&self) -> &Vector3<f64> {
        &self.steady_wind
    }

    /// Total wind at the aircraft (steady + gust), NED, m/s; the gusts are generated in the
    /// axes of `heading` (rad).
    pub fn wind_at(&self, heading: f64) -> Vector3<f64> {
        self.wind_with_heading(|| heading)
    }

    /// [`Self::wind_at`] with the heading computed only when there are gusts: the 6-DOF
    /// plant's heading is the yaw of its quaternion (two atan2 and an asin), twice a substep.
    #[inline]
    pub fn wind_with_heading(&self, heading: impl FnOnce() -> f64) -> Vector3<f64> {
        match &self.turbulence {
            Some(t) => self.steady_wind + t.gust_ned(heading()),
            None => self.steady_wind,
        }
    }

    /// Advances the gusts by `h` s at this airspeed (m/s) and altitude (m).
    pub fn step_gusts(&mut self, airspeed: f64, altitude: f64, h: f64) {
        self.step_gusts_with(|| airspeed, altitude, h);
    }

    /// [`Self::step_gusts`] with the airspeed computed only when there are gusts.
    #[inline]
    pub fn step_gusts_with(&mut self, airspeed: impl FnOnce() -> f64, altitude: f64, h: f64) {
        if let Some(t) = &mut self.turbulence {
            t.step(airspeed(), altitude, h);
        }
    }

    /// Whether [`advance`] may take `duration`: with a link latency it must be a whole number of
    /// internal steps (within 1e-9 of one), so that the delay of d steps is d·h seconds. Any
    /// duration is accepted without one. `plant` names the plant in the message.
    pub fn check_step(&self, duration: f64, plant: &str) -> Result<(), Invalid> {
        if self.link.delay() == 0 {
            return Ok(());
        }
        let n = duration / self.step;
        if (n - n.round()).abs() > 1e-9 * n.max(1.0) || n.round() < 1.0 {
            return Err(Invalid::starting("with ", Field::LinkLatency).text(format!(
                " > 0 the communication step must be a whole multiple of the {plant}'s internal \
                 step {} s (the link is sampled at it), got {duration} s",
                self.step
            )));
        }
        Ok(())
    }

    /// The number of internal steps of `duration` ([`crate::steps`]), `None` for a duration not
    /// to take (not finite, not positive, or more than [`crate::steps::MAX_SUBSTEPS`] steps).
    pub fn substeps(&self, duration: f64) -> Option<f64> {
        if !(duration.is_finite() && duration > 0.0) {
            return None;
        }
        let n = crate::steps::substep_count(duration, self.step);
        (n <= crate::steps::MAX_SUBSTEPS).then_some(n)
    }

    /// The commands the autopilot flies in this internal step: `commands` as they leave the
    /// link d steps later (the link bypassed when d = 0).
    fn through_link(&mut self, commands: &Commands) -> Commands {
        if self.link.delay() == 0 {
            *commands
        } else {
            self.link.push(*commands)
        }
    }

    /// Moves the clock on by `duration` s (after the internal steps that cover it).
    pub fn elapse(&mut self, duration: f64) {
        self.time += duration;
    }

    /// Checks surroundings restored from a serialized state: finite steady wind and clock,
    /// commands in the link and gusts; an internal step in (0, `max_step`] s.
    pub fn check_consistency(&self, max_step: f64) -> Result<(), String> {
        if !self
            .link
            .live()
            .all(|c| c.airspeed.is_finite() && c.course.is_finite() && c.altitude.is_finite())
        {
            return Err("commands in the link are not finite".into());
        }
        if let Some(t) = &self.turbulence {
            t.check_consistency()?;
        }
        let finite = self
            .steady_wind
            .iter()
            .chain(&[self.step, self.time])
            .all(|x| x.is_finite());
        if !(finite && self.step > 0.0 && self.step <= max_step) {
            return Err(format!(
                "plant surroundings are not finite or not physical: wind {:?}, step {} s, time {} s",
                self.steady_wind, self.step, self.time
            ));
        }
        Ok(())
    }
}

/// A plant's own half: its airframe, autopilot and their internal step.
pub trait Substep {
    fn surroundings_mut(&mut self) -> &mut Surroundings;

    /// What the internal steps of one communication step share, computed once from their
    /// length `h` (constants of the airframe, filter gains of the step).
    type Shared;
    fn shared(&self, h: f64) -> Self::Shared;

    /// One internal step of `h` s: the autopilot flies `commands` (already through the link);
    /// `shared` is [`Substep::shared`] of `h`.
    fn substep(&mut self, commands: &Commands, h: f64, shared: &Self::Shared);
}

/// Advances `plant` by `duration` (s) with `commands` held: n = ⌈duration/h⌉ equal internal
/// steps, each on the commands as they leave the link. Ignores a duration
/// [`Surroundings::substeps`] refuses (the FMU reports it before calling).
pub fn advance<P: Substep>(plant: &mut P, commands: &Commands, duration: f64) {
    let Some(n) = plant.surroundings_mut().substeps(duration) else {
        return;
    };
    let h = duration / n;
    let shared = plant.shared(h);
    for _ in 0..n as u64 {
        let flown = plant.surroundings_mut().through_link(commands);
        plant.substep(&flown, h, &shared);
    }
    plant.surroundings_mut().elapse(duration);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_names::Named;

    fn commands(course: f64) -> Commands {
        Commands {
            airspeed: 15.0,
            course,
            altitude: 100.0,
        }
    }

    #[test]
    fn the_link_delays_by_whole_internal_steps_and_holds_until_then() {
        let mut s = Surroundings::new(Vector3::zeros(), None, 0.01, 0.03, commands(-1.0)).unwrap();
        assert_eq!(s.link_delay_steps(), 3);
        let flown: Vec<f64> = (0..5)
            .map(|k| s.through_link(&commands(f64::from(k))).course)
            .collect();
        assert_eq!(flown, [-1.0, -1.0, -1.0, 0.0, 1.0]);
        assert!(s.check_step(0.2, "plant").is_ok());
        let e = s.check_step(0.015, "toy plant").unwrap_err().n();
        assert!(e.contains("toy plant's internal step 0.01 s"), "{e}");
        // Without latency the link is bypassed and any step is accepted.
        let mut s = Surroundings::new(Vector3::zeros(), None, 0.01, 0.0, commands(-1.0)).unwrap();
        assert_eq!(s.through_link(&commands(2.0)).course, 2.0);
        assert!(s.check_step(0.015, "plant").is_ok());
    }

    #[test]
    fn gusts_add_to_the_steady_wind_and_the_checks_name_the_parameter() {
        let steady = Vector3::new(0.0, 3.0, 0.0);
        let gusts = TurbulenceConfig {
            seed: 1,
            w20: 7.716,
        };
        let mut s = Surroundings::new(steady, Some(&gusts), 0.01, 0.0, commands(0.0)).unwrap();
        for _ in 0..100 {
            s.step_gusts(15.0, 100.0, 0.01);
        }
        assert!((s.wind_at(0.3) - steady).norm() > 1e-3, "gusts after 1 s");
        assert_eq!(
            Surroundings::new(steady, None, 0.01, 0.0, commands(0.0))
                .unwrap()
                .wind_at(0.3),
            steady
        );
        let i = InitialState::default();
        assert!(validate_shared(&steady, Some(&gusts), &i, (8.0, 40.0), 0.0).is_ok());
        let e = validate_shared(&steady, None, &i, (20.0, 40.0), 0.0)
            .unwrap_err()
            .n();
        assert!(e.contains("initial.airspeed must be in [20, 40]"), "{e}");
        let e = validate_shared(&(steady * 100.0), None, &i, (8.0, 40.0), 0.0)
            .unwrap_err()
            .n();
        assert!(e.contains("environment.windEast"), "{e}");
        let e = validate_shared(&steady, None, &i, (8.0, 40.0), 9.0)
            .unwrap_err()
            .n();
        assert!(e.contains("link.latency"), "{e}");
        assert!(s.substeps(0.2) == Some(20.0) && s.substeps(-1.0).is_none());
        assert!(s.substeps(1e300).is_none() && s.substeps(f64::NAN).is_none());
    }
}
