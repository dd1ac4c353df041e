//! Pad contacts as stiff on a light held object as on a heavy one: a contact hook on the fingers.
//!
//! rapier's contact spring scales with the pair's effective mass (stiffness m w^2), so the grip
//! force sinks the pads about a centimetre into a 20 g object, whose faceted hull then meets the pad
//! edges at a slant and is squeezed out of the jaw in the carry; a real object that light is no
//! softer than a heavy one. While a hold lasts, the hook deepens each penetrating contact between a
//! pad and the held object by `min_effective_mass / m_eff` before the solver sees it, so the solver
//! pushes back as it would for a pair of that effective mass. The scale ramps in over a short while
//! after the hold forms: at once, a hold formed with the pads deep in a berry threw it. Heavier
//! pairs, speculative (separated) contacts and every other contact stay as rapier makes them;
//! closing on an object is unchanged (a stiff pad meeting a light object kicks it away).

use rapier3d::prelude::{ContactModificationContext, PhysicsHooks, RigidBodyHandle, RigidBodySet};

/// The contact hook; the pads' colliders carry `ActiveHooks::MODIFY_SOLVER_CONTACTS`.
pub struct PadContactHooks {
    /// Pad contacts with a lighter pair are stiffened to this effective mass (kg; 0: off).
    pub min_effective_mass_kg: f32,
    /// Only contacts with this body (the held object) are stiffened: a stiff pad that meets a
    /// light object while closing kicks it away.
    pub held_body: Option<RigidBodyHandle>,
    /// Penetrations up to this depth (m) are deepened by the full scale, deeper ones by no more.
    pub stiffened_depth_m: f32,
    /// Share of the extra depth applied now (0 to 1): it ramps in after the hold forms.
    pub ramp: f32,
}

/// The share of the stiffening applied `age_s` after the hold formed, ramping in over `ramp_s`.
pub fn ramp(age_s: f64, ramp_s: f64) -> f32 {
    if ramp_s <= 0.0 {
        return 1.0;
    }
    (age_s / ramp_s).clamp(0.0, 1.0) as f32
}

/// How much deeper a penetrating pad contact is made to look, for bodies of inverse masses
/// `inv_mass_kg` (0 for a fixed body): at least 1.
pub fn depth_scale(min_effective_mass_kg: f32, inv_mass_kg: [f32; 2]) -> f32 {
    let inv_effective = inv_mass_kg[0] + inv_mass_kg[1];
    (min_effective_mass_kg * inv_effective).max(1.0)
}

/// The separation the solver sees for a pad contact at separation `dist_m` (negative:
/// penetrating), deepened by `scale` over its first `stiffened_depth_m`.
pub fn stiffened_dist_m(dist_m: f32, scale: f32, stiffened_depth_m: f32) -> f32 {
    if dist_m >= 0.0 {
        return dist_m;
    }
    let depth = -dist_m;
    -(depth + (scale - 1.0) * depth.min(stiffened_depth_m))
}

fn inv_mass(bodies: &RigidBodySet, handle: Option<RigidBodyHandle>) -> f32 {
    handle
        .and_then(|h| bodies.get(h))
        .filter(|b| b.is_dynamic())
        .map_or(0.0, |b| {
            let m = b.mass();
            if m > 0.0 { 1.0 / m } else { 0.0 }
        })
}

impl PhysicsHooks for PadContactHooks {
    fn modify_solver_contacts(&self, context: &mut ContactModificationContext) {
        let Some(held) = self.held_body else {
            return;
        };
        if self.min_effective_mass_kg <= 0.0
            || (context.rigid_body1 != Some(held) && context.rigid_body2 != Some(held))
        {
            return;
        }
        let full_scale = depth_scale(
            self.min_effective_mass_kg,
            [
                inv_mass(context.bodies, context.rigid_body1),
                inv_mass(context.bodies, context.rigid_body2),
            ],
        );
        let scale = 1.0 + (full_scale - 1.0) * self.ramp.clamp(0.0, 1.0);
        if scale <= 1.0 {
            return;
        }
        if let Some(manifold) = context.rigid_mut() {
            for contact in manifold.solver_contacts.iter_mut() {
                contact.dist = stiffened_dist_m(contact.dist, scale, self.stiffened_depth_m);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn light_pairs_are_scaled_to_the_minimum_effective_mass() {
        // A 0.2 kg finger on a 20 g berry: effective mass 18.2 g, scaled to 0.1 kg.
        let s = depth_scale(0.1, [1.0 / 0.2, 1.0 / 0.02]);
        assert!((s - 0.1 * (5.0 + 50.0)).abs() < 1e-4, "{s}");
        // A 1 kg bottle (effective 0.167 kg) and a pad on the fixed tote (0.2 kg) stay as they are.
        assert_eq!(depth_scale(0.1, [1.0 / 0.2, 1.0]), 1.0);
        assert_eq!(depth_scale(0.1, [1.0 / 0.2, 0.0]), 1.0);
        // Off.
        assert_eq!(depth_scale(0.0, [5.0, 50.0]), 1.0);
        // Separated contacts stay; 1 mm looks 4 mm deep at scale 4; beyond 2 mm the extra stops
        // growing (10 mm looks 16 mm deep).
        assert_eq!(stiffened_dist_m(0.001, 4.0, 0.002), 0.001);
        assert!((stiffened_dist_m(-0.001, 4.0, 0.002) + 0.004).abs() < 1e-7);
        assert!((stiffened_dist_m(-0.010, 4.0, 0.002) + 0.016).abs() < 1e-7);
    }

    #[test]
    fn the_stiffening_ramps_in_after_the_hold_forms() {
        assert_eq!(ramp(0.0, 0.0), 1.0);
        assert_eq!(ramp(0.05, 0.2), 0.25);
        assert_eq!(ramp(0.5, 0.2), 1.0);
    }
}
