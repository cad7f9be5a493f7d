//! Eq. (9): moment of inertia of the rotating parts from plain shapes.

use super::FanGeometry;
use crate::PhysicsError;
use crate::valid;
use std::f64::consts::PI;

/// Eq. (9) of the paper: `J_tot = J_M + (ρπ/2)·(d·r_out⁴ + Σ lᵢ·(r_out⁴ − r_in,i⁴))`.
///
/// *Model.* A solid disc (back plate, thickness d) plus coaxial annuli / hollow cylinders of
/// axial length lᵢ between the inner **radius** r_in,i and the common outer radius r_out, each
/// contributing ½·m·(r_out² + r_in,i²), plus the motor rotor J_M.
/// *Assumptions.* Uniform density; all shapes share r_out (as in the paper); blades, hub and
/// fasteners are smeared into the rings.
/// *Errors.* Non-finite or negative values, ρ ≤ 0 or r_out ≤ 0, or a ring with
/// r_in,i ∉ [0, r_out).
/// *Units.* m, kg/m³, kg·m² in; kg·m² out.
pub fn inertia_kgm2(geometry: &FanGeometry) -> Result<f64, PhysicsError> {
    let g = geometry;
    valid::non_negative("motor_inertia_kgm2", g.motor_inertia_kgm2)?;
    valid::non_negative("sheet_thickness_m", g.sheet_thickness_m)?;
    valid::positive("steel_density_kg_m3", g.steel_density_kg_m3)?;
    valid::positive("outer_radius_m", g.outer_radius_m)?;
    let r4 = g.outer_radius_m.powi(4);
    let mut volume_term = g.sheet_thickness_m * r4;
    for (i, ring) in g.rings.iter().enumerate() {
        valid::non_negative(&format!("ring {i} length_m"), ring.length_m)?;
        if !(ring.inner_radius_m.is_finite()
            && ring.inner_radius_m >= 0.0
            && ring.inner_radius_m < g.outer_radius_m)
        {
            return Err(PhysicsError::invalid(
                format!("ring {i} inner_radius_m"),
                ring.inner_radius_m,
                "a radius in [0, outer_radius_m)",
            ));
        }
        volume_term += ring.length_m * (r4 - ring.inner_radius_m.powi(4));
    }
    Ok(g.motor_inertia_kgm2 + g.steel_density_kg_m3 * PI / 2.0 * volume_term)
}

#[cfg(test)]
mod tests {
    use super::super::Ring;
    use super::*;

    fn geometry() -> FanGeometry {
        FanGeometry {
            motor_inertia_kgm2: 0.0,
            steel_density_kg_m3: 1.0,
            outer_radius_m: 1.0,
            sheet_thickness_m: 1.0,
            rings: vec![],
        }
    }

    #[test]
    fn unit_disc_is_pi_over_two() {
        assert!((inertia_kgm2(&geometry()).unwrap() - PI / 2.0).abs() < 1e-15);
    }

    #[test]
    fn bad_rings_are_errors() {
        let mut g = geometry();
        g.rings = vec![Ring {
            length_m: 0.1,
            inner_radius_m: 1.0,
        }];
        assert!(inertia_kgm2(&g).is_err());
        g.rings = vec![Ring {
            length_m: -0.1,
            inner_radius_m: 0.5,
        }];
        assert!(inertia_kgm2(&g).is_err());
        let g = FanGeometry {
            steel_density_kg_m3: 0.0,
            ..geometry()
        };
        assert!(inertia_kgm2(&g).is_err());
        let g = FanGeometry {
            outer_radius_m: f64::NAN,
            ..geometry()
        };
        assert!(inertia_kgm2(&g).is_err());
    }
}
