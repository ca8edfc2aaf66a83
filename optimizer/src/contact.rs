//! The contact stress figure the contact limits bound: the exact largest Hertz pressure of a
//! design over a revolution ([`camdesign::ContactModel::max_pressure`]) with its proven gap.

use camdesign::{CamLaw, ContactModel, DriveModel, SliderLoads};

use crate::problem::Capsule;

/// The largest contact pressure of a design and the yield onset it is measured against.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ContactFigure {
    /// Proven upper bound of the largest peak pressure over a revolution (the attained value
    /// plus its gap), Pa: what a limit must meet.
    pub bound: f64,
    /// The attained largest pressure, Pa.
    pub pressure: f64,
    /// Its proven gap, Pa.
    pub gap: f64,
    /// The weaker material's yield-onset pressure, Pa.
    pub yield_onset: f64,
}

impl ContactFigure {
    /// The yield margin the limit bounds, from the proven pressure bound (conservative).
    pub(crate) fn yield_margin(&self) -> f64 {
        if self.bound > 0.0 {
            self.yield_onset / self.bound
        } else {
            f64::MAX
        }
    }
}

/// The contact figure of `law` with the capsule's loads at `preload`; `Err` with the reason
/// where the drive or the contact model refuses the design (a self-locking slope, a crest no
/// rounder than the tip), which no contact limit can accept.
pub(crate) fn contact_figure(
    c: &Capsule,
    law: &CamLaw,
    preload: f64,
) -> Result<ContactFigure, String> {
    let setup = c
        .contact
        .ok_or_else(|| "no contact shape and materials".to_string())?;
    let loads = SliderLoads { preload, ..c.loads };
    let drive = DriveModel::new(law, c.sliders, loads, c.bearing_loss, c.inner_radius)
        .map_err(|e| e.to_string())?;
    let model = ContactModel::new(&drive, setup.tip, setup.materials).map_err(|e| e.to_string())?;
    let max = model.max_pressure(c.omega);
    Ok(ContactFigure {
        bound: max.pressure + max.gap,
        pressure: max.pressure,
        gap: max.gap,
        yield_onset: model.yield_onset(),
    })
}
