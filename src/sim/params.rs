//! The physics recipe as one struct, like rapier's `IntegrationParameters`: every number the
//! simulation tunes, with its unit and why it has the value it has. Several rapier defaults
//! silently break grasping (docs/ARCHITECTURE.md, "Physics recipe").
//!
//! `Default` is the shipped recipe; [`PhysicsParams::set`] changes one field by name at run time
//! (`pickmap --physics grip_force_n=80 ...`), so a sweep needs no rebuild.

use serde::{Deserialize, Serialize};

/// Every tunable of the simulation. Field names are the keys of `--physics KEY=VALUE`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PhysicsParams {
    /// Physics step (s): 1/240 s, PyBullet's default and the homework's.
    pub dt_s: f64,
    /// Solver iterations per step: 8 jitters less than rapier's 4.
    pub solver_iterations: usize,
    /// Contact softness natural frequency (Hz); rapier's default 30 lets light fingers punch through.
    pub contact_natural_frequency_hz: f32,
    /// The fastest the solver pushes penetrating bodies apart (m/s; rapier's default 3): deep
    /// penetrations recover at no more than this, instead of exploding apart (1 m/s dropped more
    /// mesh objects in the carry).
    pub max_corrective_velocity_m_s: f32,
    /// Pad friction where the gripper URDF gives none (combined with Max); object friction comes
    /// from each URDF (0.8 for ours).
    pub pad_friction: f64,
    /// Mass of each finger (kg).
    pub finger_mass_kg: f64,
    /// Closing and opening speed of the fingers' servo target (m/s).
    pub finger_speed_m_s: f32,
    /// Grip-force limit of each finger's motor (N; the 2F-85 is set between 20 and 235): 70 N
    /// squeezes light objects out of the pads less often than 100 N and still carries a 1 kg drill.
    pub grip_force_n: f32,
    /// Finger position servo stiffness (N/m); with the force limit it closes at a bounded speed
    /// and grips at `grip_force_n`.
    pub finger_servo_stiffness_n_m: f32,
    /// Finger position servo damping (N s/m): 400 is twice critical for a 0.2 kg finger on the
    /// 50 000 N/m servo, so a finger does not ring against what it squeezes, as a 2F-85's geared,
    /// non-backdrivable finger does not (at 100 the pads' force on a 20 g berry swung between 25
    /// and 125 N from step to step until the hold let go).
    pub finger_servo_damping_n_s_m: f32,
    /// The fingers count as blocked once they lag the closing sweep by this much (m).
    pub finger_stall_lag_m: f64,
    /// Linkage between the two fingers' travels (N/m): explicit forces, so the stiffness stays well
    /// inside what a 0.2 kg finger at 1/240 s integrates stably.
    pub linkage_stiffness_n_m: f64,
    /// Damping of the linkage (N s/m). 0: as an explicit force it is unstable with a light object
    /// between the pads (40 shook a berry loose at 120 Hz in the carry); the servo's own damping,
    /// which the solver applies implicitly, damps the linkage enough.
    pub linkage_damping_n_s_m: f64,
    /// Each pad must press the object with at least this share of the grip force before the
    /// friction hold forms (1).
    pub hold_attach_force_fraction: f64,
    /// Below this pad force on either side the object is no longer squeezed and the hold ends (N).
    pub hold_release_force_n: f64,
    /// While a hold lasts, the pads' contacts on a held object lighter than this (effective mass of
    /// finger and object, kg) are made as stiff as on a pair this heavy (see `sim::pad_contact`);
    /// 0 turns it off.
    pub pad_contact_min_effective_mass_kg: f32,
    /// Penetrations up to this depth (m) are deepened by the stiffening's full scale, deeper ones
    /// by no more (1: every depth; a 2 mm cap gave most of the mesh set's gain back).
    pub pad_contact_stiffened_depth_m: f32,
    /// The stiffening grows from none to its full scale over this long after the hold forms (s; 0:
    /// at once), so a hold that forms with the pads deep in the object does not throw it.
    pub pad_contact_ramp_s: f32,
    /// Joint speed limit of arm moves without a load (rad/s).
    pub joint_speed_rad_s: f64,
    /// Joint acceleration limit of arm moves without a load (rad/s^2).
    pub joint_acceleration_rad_s2: f64,
    /// Joint speed while carrying an object (rad/s): the swing home after a lift that holds
    /// something, and the move to tote 2. Gentler, so objects held off-centre do not swing out
    /// or shake loose.
    pub carry_speed_rad_s: f64,
    /// Joint acceleration while carrying (rad/s^2).
    pub carry_acceleration_rad_s2: f64,
    /// Speed of the straight tool moves, descent and lift (m/s).
    pub linear_speed_m_s: f64,
    /// Acceleration of the straight tool moves (m/s^2).
    pub linear_acceleration_m_s2: f64,
    /// The lift moves the hand this far (m, at most) toward the middle of tote 1 in the floor plane,
    /// after its first [`Self::lift_straight_m`] straight up, so an object that slips or swings out
    /// of the jaw above the rim falls back into the tote instead of over its wall (0: straight up;
    /// 0.1 halved the oracle's lost objects over 210 bins and left as many in tote 1).
    pub lift_inward_m: f64,
    /// How far the lift rises straight up before it moves inward (m): clear of the neighbours.
    pub lift_straight_m: f64,
    /// The descent stops where the hand presses objects down harder than this (N), as the UR5's
    /// force limit stops the arm: a kinematic arm would otherwise drive an object into the floor.
    pub descent_force_limit_n: f64,
    /// After the release over tote 2 the hand checks that it is empty: an object still pressing
    /// down on the gripper or the arm with more than this (N, its weight; 0.1 N is 10 g), hung on a
    /// finger or riding on another, or one still between the open pads, is tilted off before the
    /// swing home, which threw such objects out of the totes.
    pub place_empty_load_n: f64,
    /// How far that shake tilts the hand (rad, about the closing axis through the tool tip, once
    /// each way; 0: no shake).
    pub shake_tilt_rad: f64,
    /// Angular damping of objects (1/s), standing in for rolling resistance.
    pub object_angular_damping_per_s: f32,
    /// An object is at rest below this speed (m/s).
    pub rest_linear_m_s: f64,
    /// An object is at rest below this angular speed (rad/s).
    pub rest_angular_rad_s: f64,
    /// How many times spawning drops again an object that bounced out of tote 1.
    pub max_spawn_redrops: usize,
    /// Longest settling of one dropped object before a warning (s).
    pub settle_one_max_s: f64,
    /// Longest settling of the whole pile before a warning (s).
    pub settle_all_max_s: f64,
}

impl Default for PhysicsParams {
    fn default() -> Self {
        Self {
            dt_s: 1.0 / 240.0,
            solver_iterations: 8,
            contact_natural_frequency_hz: 100.0,
            max_corrective_velocity_m_s: 3.0,
            pad_friction: 1.0,
            finger_mass_kg: 0.2,
            finger_speed_m_s: 0.1,
            grip_force_n: 70.0,
            finger_servo_stiffness_n_m: 50_000.0,
            finger_servo_damping_n_s_m: 400.0,
            finger_stall_lag_m: 0.003,
            linkage_stiffness_n_m: 5_000.0,
            linkage_damping_n_s_m: 0.0,
            hold_attach_force_fraction: 0.5,
            hold_release_force_n: 1.0,
            pad_contact_min_effective_mass_kg: 0.1,
            pad_contact_stiffened_depth_m: 1.0,
            pad_contact_ramp_s: 0.1,
            joint_speed_rad_s: 3.0,
            joint_acceleration_rad_s2: 10.0,
            carry_speed_rad_s: 1.5,
            carry_acceleration_rad_s2: 1.5,
            linear_speed_m_s: 1.0,
            linear_acceleration_m_s2: 4.0,
            lift_inward_m: 0.1,
            lift_straight_m: 0.1,
            descent_force_limit_n: 150.0,
            place_empty_load_n: 0.1,
            shake_tilt_rad: 1.5,
            object_angular_damping_per_s: 2.0,
            rest_linear_m_s: 0.01,
            rest_angular_rad_s: 0.1,
            max_spawn_redrops: 3,
            settle_one_max_s: 3.0,
            settle_all_max_s: 5.0,
        }
    }
}

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ParamsError {
    #[error("'{0}' is not KEY=VALUE (e.g. grip_force_n=80)")]
    NotKeyValue(String),
    #[error("there is no physics parameter '{key}'; the parameters are: {known}")]
    UnknownKey { key: String, known: String },
    #[error("physics parameter {key}={value}: {reason}")]
    BadValue {
        key: String,
        value: String,
        reason: String,
    },
}

impl PhysicsParams {
    /// The field names, in declaration order.
    pub fn keys() -> Vec<String> {
        match serde_json::to_value(Self::default()) {
            Ok(serde_json::Value::Object(map)) => map.keys().cloned().collect(),
            _ => Vec::new(),
        }
    }

    /// Sets the field `key` to `value` (a number), checking its range.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ParamsError> {
        let bad = |reason: String| ParamsError::BadValue {
            key: key.into(),
            value: value.into(),
            reason,
        };
        let serde_json::Value::Object(mut map) =
            serde_json::to_value(&*self).map_err(|e| bad(e.to_string()))?
        else {
            return Err(bad("the parameters do not serialise as a map".into()));
        };
        let Some(slot) = map.get_mut(key) else {
            return Err(ParamsError::UnknownKey {
                key: key.into(),
                known: Self::keys().join(", "),
            });
        };
        let parsed: serde_json::Value = serde_json::from_str(value.trim())
            .map_err(|_| bad("not a number".into()))
            .and_then(|v: serde_json::Value| {
                if v.is_number() {
                    Ok(v)
                } else {
                    Err(bad("not a number".into()))
                }
            })?;
        *slot = parsed;
        let updated: Self = serde_json::from_value(serde_json::Value::Object(map))
            .map_err(|e| bad(format!("wrong kind of number ({e})")))?;
        updated.check(key).map_err(bad)?;
        *self = updated;
        Ok(())
    }

    /// Applies `KEY=VALUE` overrides in order.
    pub fn with_overrides<S: AsRef<str>>(mut self, overrides: &[S]) -> Result<Self, ParamsError> {
        for item in overrides {
            let item = item.as_ref();
            let (key, value) = item
                .split_once('=')
                .ok_or_else(|| ParamsError::NotKeyValue(item.into()))?;
            self.set(key.trim(), value)?;
        }
        Ok(self)
    }

    /// The fields that differ from the shipped recipe, as `key=value` (empty: the defaults).
    pub fn overrides(&self) -> Vec<String> {
        let (Ok(serde_json::Value::Object(now)), Ok(serde_json::Value::Object(shipped))) = (
            serde_json::to_value(self),
            serde_json::to_value(Self::default()),
        ) else {
            return Vec::new();
        };
        now.iter()
            .filter(|(k, v)| shipped.get(*k) != Some(v))
            .map(|(k, v)| format!("{k}={v}"))
            .collect()
    }

    /// Checks the field `key` is in range (why a value is needed is in its doc).
    fn check(&self, key: &str) -> Result<(), String> {
        let value = match serde_json::to_value(self) {
            Ok(serde_json::Value::Object(map)) => map.get(key).and_then(|v| v.as_f64()),
            _ => None,
        };
        let Some(v) = value else {
            return Err("not a number".into());
        };
        if !v.is_finite() {
            return Err("not finite".into());
        }
        let (least, strictly) = match key {
            "dt_s"
            | "solver_iterations"
            | "contact_natural_frequency_hz"
            | "max_corrective_velocity_m_s"
            | "pad_contact_stiffened_depth_m"
            | "finger_mass_kg"
            | "finger_speed_m_s"
            | "grip_force_n"
            | "finger_servo_stiffness_n_m"
            | "finger_stall_lag_m"
            | "joint_speed_rad_s"
            | "joint_acceleration_rad_s2"
            | "carry_speed_rad_s"
            | "carry_acceleration_rad_s2"
            | "linear_speed_m_s"
            | "linear_acceleration_m_s2"
            | "descent_force_limit_n"
            | "rest_linear_m_s"
            | "rest_angular_rad_s"
            | "settle_one_max_s"
            | "settle_all_max_s" => (0.0, true),
            _ => (0.0, false),
        };
        if strictly && v <= least {
            return Err(format!("must be above {least}"));
        }
        if v < least {
            return Err(format!("must be at least {least}"));
        }
        if key == "dt_s" && v > 0.05 {
            return Err("a step longer than 0.05 s cannot hold a grasp".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_changes_one_field_and_overrides_name_it() {
        let mut p = PhysicsParams::default();
        p.set("grip_force_n", "80").unwrap();
        assert_eq!(p.grip_force_n, 80.0);
        assert_eq!(p.overrides(), vec!["grip_force_n=80.0".to_string()]);
        let back = PhysicsParams::default()
            .with_overrides(&["grip_force_n=80", "solver_iterations = 12"])
            .unwrap();
        assert_eq!(back.solver_iterations, 12);
        assert_eq!(back.grip_force_n, 80.0);
    }

    #[test]
    fn bad_overrides_are_clear_errors_and_change_nothing() {
        let mut p = PhysicsParams::default();
        let unknown = p.set("grip_force", "80").unwrap_err();
        assert!(unknown.to_string().contains("grip_force_n"), "{unknown}");
        for (key, value) in [
            ("grip_force_n", "-1"),
            ("grip_force_n", "strong"),
            ("dt_s", "0"),
            ("dt_s", "1"),
            ("solver_iterations", "2.5"),
            ("solver_iterations", "0"),
            ("pad_friction", "-0.1"),
        ] {
            let e = p.set(key, value).unwrap_err();
            assert!(
                matches!(e, ParamsError::BadValue { .. }),
                "{key}={value}: {e}"
            );
        }
        assert_eq!(p, PhysicsParams::default());
        assert!(matches!(
            PhysicsParams::default().with_overrides(&["grip_force_n"]),
            Err(ParamsError::NotKeyValue(_))
        ));
    }

    #[test]
    fn every_field_has_a_key_and_defaults_override_nothing() {
        assert_eq!(PhysicsParams::keys().len(), 35);
        assert!(PhysicsParams::default().overrides().is_empty());
    }
}
