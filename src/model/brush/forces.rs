/// Fx, Fy, Mz of the brush model at longitudinal slip `kappa` [-], side-slip angle `alpha`
/// [rad] and load `fz` [N] (see the module docs for equations, signs and limits).
///
/// ```
/// use vdyn::model::brush::{forces, exercise_params};
/// let p = exercise_params();
/// // Wheel lock: the force points along the sliding velocity.
/// let f = forces(-1.0, 0.0, 4000.0, &p).unwrap();
/// assert_eq!((f.fx, f.fy, f.mz), (-1.2 * 4000.0, 0.0, 0.0));
/// ```
pub fn forces(kappa: f64, alpha: f64, fz: f64, p: &BrushParams) -> Result<Forces, BrushError> {
    if !fz.is_finite() {
        return Err(BrushError::NotFinite("Fz"));
    }
    if fz < 0.0 {
        return Err(BrushError::NegativeLoad(fz));
    }
    AtLoad::new(fz, p).forces(kappa, alpha)
}
