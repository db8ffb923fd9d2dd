//! The thesis's aberration formulas exactly as printed, for the emulations and for showing
//! where they break (docs/physics.md §1.5). The renderer itself uses `relativity::Boost`.
//!
//! With θ the angle between the velocity and the viewing direction and k = √((1−β)/(1+β)):
//! - eq. 2.3 (vertex, world → observer): θ′ = 2 atan(k tan(θ/2));
//! - eq. 2.4 (pixel, observer → world): θ = 2 atan(tan(θ′/2) / k).
//!
//! Both are correct in value. Their numerics are not: k from a stored β loses accuracy near
//! c (1e-5 relative at β = 1−1e-12 in f64), in f32 k becomes 0 at β ≥ 1−3e-8 (eq. 2.4 then
//! divides by zero), and tan(θ/2) at θ = fl32(π) > π turns θ′ into −π.

/// k = √((1−β)/(1+β)) formed from β, as the thesis does.
pub fn k(beta: f64) -> f64 {
    ((1.0 - beta) / (1.0 + beta)).sqrt()
}

/// Thesis eq. 2.3: the observer-frame angle of a vertex at world angle `theta` from the motion.
pub fn eq_2_3(theta: f64, beta: f64) -> f64 {
    2.0 * (k(beta) * (0.5 * theta).tan()).atan()
}

/// Thesis eq. 2.4: the world angle of a pixel at observer angle `theta_obs` from the motion.
pub fn eq_2_4(theta_obs: f64, beta: f64) -> f64 {
    2.0 * ((0.5 * theta_obs).tan() / k(beta)).atan()
}

/// Eq. 2.3 in f32, as a GPU vertex shader computes it.
pub fn eq_2_3_f32(theta: f32, beta: f32) -> f32 {
    let k = ((1.0 - beta) / (1.0 + beta)).sqrt();
    2.0 * (k * (0.5 * theta).tan()).atan()
}
