//! Design rules in the head-angle × trail plane (the report's Figure 4).
//!
//! The report's rule came from a proposed ISO standard (its Reference 7) whose limits are
//! lost with the figure. The same kind of rule stands in ISO 4210-2 Annex A (informative):
//! head angle 65°–75°, and the steer axis must meet the vertical through the front axle
//! between 0.15 R and 0.60 R above the ground. With ground trail `t_g = t / cos σ` (t the
//! mechanical trail) that is `0.15 R tan σ ≤ t_g ≤ 0.60 R tan σ`, i.e.
//! `0.15 R sin σ ≤ t ≤ 0.60 R sin σ` in mechanical trail.

use crate::calspan::CalspanBicycle;

/// Which trail a rule or an axis speaks of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrailKind {
    /// Normal to the steer axis (the report's t).
    Mechanical,
    /// Along the ground, t / cos σ.
    Ground,
}

/// A design rule.
#[derive(Clone, Debug, PartialEq)]
pub enum DesignRule {
    /// ISO 4210-2 Annex A: head angle 65–75°, steer axis crossing the front-axle vertical
    /// between 0.15 R and 0.60 R above the ground.
    Iso4210Annex,
    /// A polygon in (head angle rad, trail m) supplied by the user.
    Polygon {
        /// Name.
        name: String,
        /// Which trail the polygon is in.
        trail: TrailKind,
        /// Vertices (head angle rad, trail m).
        vertices: Vec<(f64, f64)>,
    },
}

/// The result of checking a bicycle.
#[derive(Clone, Debug, PartialEq)]
pub struct RuleCheck {
    /// Inside the region.
    pub pass: bool,
    /// Why not, in words, SI lengths in mm (empty when it passes).
    pub reasons: Vec<String>,
    /// Why not, as numbers (SI), for a front end to state in the bicycle's own units.
    pub violations: Vec<Violation>,
}

/// One way a bicycle falls outside a design rule (SI: rad, m).
#[derive(Clone, Debug, PartialEq)]
pub enum Violation {
    /// The head angle is outside the rule's band.
    HeadAngle {
        /// The bicycle's head angle (rad).
        value: f64,
        /// The band (rad).
        allowed: (f64, f64),
    },
    /// The ground trail is outside 0.15 R tan σ to 0.60 R tan σ.
    GroundTrail {
        /// The bicycle's ground trail (m).
        value: f64,
        /// The band (m).
        allowed: (f64, f64),
    },
    /// The (head angle, trail) point is outside a user polygon.
    OutsidePolygon {
        /// Head angle (rad).
        head_angle: f64,
        /// Trail (m), of the polygon's kind.
        trail: f64,
        /// Which trail.
        kind: TrailKind,
        /// The polygon's name.
        name: String,
    },
}

fn trail_of(b: &CalspanBicycle, kind: TrailKind) -> f64 {
    match kind {
        TrailKind::Mechanical => b.trail,
        TrailKind::Ground => b.trail / b.steer_axis_tilt.cos(),
    }
}

fn inside(p: (f64, f64), poly: &[(f64, f64)]) -> bool {
    let mut c = false;
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + n - 1) % n]);
        if (a.1 > p.1) != (b.1 > p.1) && p.0 < (b.0 - a.0) * (p.1 - a.1) / (b.1 - a.1) + a.0 {
            c = !c;
        }
    }
    c
}

impl DesignRule {
    /// Its name.
    pub fn name(&self) -> String {
        match self {
            DesignRule::Iso4210Annex => "ISO 4210-2 Annex A: head angle 65-75 deg, steer axis meets the front-axle vertical 0.15 R to 0.60 R above ground".into(),
            DesignRule::Polygon { name, .. } => name.clone(),
        }
    }

    /// The region as a polygon in (head angle rad, trail m) of the given kind, for wheel
    /// radius `r` (m).
    pub fn region(&self, r: f64, kind: TrailKind) -> Vec<(f64, f64)> {
        match self {
            DesignRule::Iso4210Annex => {
                let n = 40;
                let head = |k: usize| (65.0 + 10.0 * k as f64 / n as f64).to_radians();
                let bound = |h: f64, f: f64| {
                    let sigma = std::f64::consts::FRAC_PI_2 - h;
                    let t_g = f * r * sigma.tan();
                    match kind {
                        TrailKind::Ground => t_g,
                        TrailKind::Mechanical => t_g * sigma.cos(),
                    }
                };
                let mut poly: Vec<(f64, f64)> =
                    (0..=n).map(|k| (head(k), bound(head(k), 0.15))).collect();
                poly.extend((0..=n).rev().map(|k| (head(k), bound(head(k), 0.60))));
                poly
            }
            DesignRule::Polygon {
                trail, vertices, ..
            } => {
                if *trail == kind {
                    vertices.clone()
                } else {
                    // Converting a polygon between trail kinds bends its edges: sample them.
                    let mut out = Vec::new();
                    for i in 0..vertices.len() {
                        let (a, b) = (vertices[i], vertices[(i + 1) % vertices.len()]);
                        for k in 0..20 {
                            let t = k as f64 / 20.0;
                            let (h, tr) = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
                            let sigma = std::f64::consts::FRAC_PI_2 - h;
                            out.push((
                                h,
                                if kind == TrailKind::Ground {
                                    tr / sigma.cos()
                                } else {
                                    tr * sigma.cos()
                                },
                            ));
                        }
                    }
                    out
                }
            }
        }
    }

    /// Checks a bicycle.
    pub fn check(&self, b: &CalspanBicycle) -> RuleCheck {
        let head = b.head_angle();
        let mut reasons = Vec::new();
        let mut violations = Vec::new();
        match self {
            DesignRule::Iso4210Annex => {
                let hd = head.to_degrees();
                if !(65.0..=75.0).contains(&hd) {
                    reasons.push(format!("head angle {hd:.2} deg is outside 65-75 deg"));
                    violations.push(Violation::HeadAngle {
                        value: head,
                        allowed: (65f64.to_radians(), 75f64.to_radians()),
                    });
                }
                let sigma = b.steer_axis_tilt;
                let t_g = trail_of(b, TrailKind::Ground);
                let (lo, hi) = (
                    0.15 * b.wheel_radius * sigma.tan(),
                    0.60 * b.wheel_radius * sigma.tan(),
                );
                if t_g < lo || t_g > hi {
                    violations.push(Violation::GroundTrail {
                        value: t_g,
                        allowed: (lo, hi),
                    });
                    reasons.push(format!(
                        "ground trail {:.1} mm is outside {:.1}-{:.1} mm (0.15 R tan σ to 0.60 R tan σ)",
                        t_g * 1e3,
                        lo * 1e3,
                        hi * 1e3
                    ));
                }
            }
            DesignRule::Polygon {
                trail,
                vertices,
                name,
            } => {
                let p = (head, trail_of(b, *trail));
                if !inside(p, vertices) {
                    violations.push(Violation::OutsidePolygon {
                        head_angle: head,
                        trail: p.1,
                        kind: *trail,
                        name: name.clone(),
                    });
                    reasons.push(format!(
                        "head angle {:.2} deg, trail {:.1} mm is outside {name}",
                        head.to_degrees(),
                        p.1 * 1e3
                    ));
                }
            }
        }
        RuleCheck {
            pass: reasons.is_empty(),
            reasons,
            violations,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testdata::{configurations, IN};

    #[test]
    fn the_report_configurations_against_iso_4210_2() {
        // Spec: with t_g = t / cos σ, 3, 4 and 5 fail and 2 passes, as printed; 1 (and 6, 7,
        // 8, which share its geometry) land just outside (3.21 > 3.13 in).
        let pass: Vec<bool> = configurations()
            .iter()
            .map(|b| DesignRule::Iso4210Annex.check(b).pass)
            .collect();
        assert_eq!(
            pass,
            [false, true, false, false, false, false, false, false]
        );
        let b = configurations()[0];
        let t_g = b.trail / b.steer_axis_tilt.cos();
        let hi = 0.60 * b.wheel_radius * b.steer_axis_tilt.tan();
        assert!((t_g / IN - 3.21).abs() < 0.005 && (hi / IN - 3.13).abs() < 0.005);
        // Read as ground trail, the baseline's 3.0 in would pass.
        let as_ground = CalspanBicycle {
            trail: 3.0 * IN * b.steer_axis_tilt.cos(),
            ..b
        };
        assert!(DesignRule::Iso4210Annex.check(&as_ground).pass);
    }

    #[test]
    fn polygons_and_regions_agree_with_checks() {
        let rule = DesignRule::Polygon {
            name: "box".into(),
            trail: TrailKind::Mechanical,
            vertices: vec![(1.1, 0.02), (1.3, 0.02), (1.3, 0.09), (1.1, 0.09)],
        };
        let b = configurations()[0]; // head 69° = 1.204 rad, trail 0.0762 m
        assert!(rule.check(&b).pass);
        assert!(!rule.check(&CalspanBicycle { trail: 0.1, ..b }).pass);
        let region = DesignRule::Iso4210Annex.region(b.wheel_radius, TrailKind::Mechanical);
        assert!(inside(
            (
                b.head_angle(),
                0.5 * (0.15 + 0.60) * b.wheel_radius * b.steer_axis_tilt.sin()
            ),
            &region
        ));
    }
}
