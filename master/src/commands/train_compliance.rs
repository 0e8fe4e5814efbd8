//! `pgnn train`'s physics-compliance options (docs "Off the training motion"):
//! `--compliance-envelope G` (gamma_ZE, on the envelope's grid) and `--compliance-data G`
//! (gamma_ZN, on the training points), with the operating envelope the user declares,
//! `--envelope-velocity V --envelope-acceleration A [--envelope-position MIN,MAX]`.

use pgnn_physics::envelope::Envelope;
use pgnn_physics::identification::IoData;
use pgnn_training::compliance::Compliance;

/// The operating envelope the user declares (`pgnn train`'s compliance, `pgnn study
/// --extrapolation`): the machine's limits, never the data's.
#[derive(Debug, Default, clap::Args)]
pub struct EnvelopeArgs {
    /// The machine's speed limit [m/s]: the envelope's velocities span -V .. V.
    #[arg(long)]
    pub envelope_velocity: Option<f64>,
    /// The machine's acceleration limit [m/s^2]: the envelope's accelerations span -A .. A.
    #[arg(long)]
    pub envelope_acceleration: Option<f64>,
    /// The stroke `MIN,MAX` [m] (default: `pgnn train` the positions the identification
    /// data cover, `pgnn study` the identification motion's `0 .. distance`).
    #[arg(
        long,
        value_delimiter = ',',
        num_args = 2,
        allow_negative_numbers = true
    )]
    pub envelope_position: Option<Vec<f64>>,
}

impl EnvelopeArgs {
    /// The envelope when `used` (`None` otherwise, and an error if any `--envelope-*` was
    /// given then); `user` names the options that need it, `stroke` the default stroke.
    pub fn envelope(
        &self,
        used: bool,
        user: &str,
        stroke: impl FnOnce() -> [f64; 2],
    ) -> Result<Option<Envelope>, String> {
        let given = self.envelope_velocity.is_some()
            || self.envelope_acceleration.is_some()
            || self.envelope_position.is_some();
        if !used {
            if given {
                return Err(format!(
                    "--envelope-* declare the envelope of {user}, which is not given"
                ));
            }
            return Ok(None);
        }
        let (Some(velocity), Some(acceleration)) =
            (self.envelope_velocity, self.envelope_acceleration)
        else {
            return Err(format!(
                "{user} requires the operating envelope: --envelope-velocity V --envelope-acceleration A (the machine's limits, not the data's)"
            ));
        };
        let position = match self.envelope_position.as_deref() {
            Some([lo, hi]) => [*lo, *hi],
            _ => stroke(),
        };
        let e = Envelope {
            velocity,
            acceleration,
            position,
        };
        e.validate().map_err(|e| e.to_string())?;
        Ok(Some(e))
    }
}

/// The compliance options of `pgnn train`.
#[derive(Debug, Default, clap::Args)]
pub struct ComplianceArgs {
    /// gamma_ZE: pull the output towards the friction compensator on a 20 x 20 x 20 grid
    /// of states over the declared operating envelope (a number >= 0; 0, the default, is
    /// off). Needs --envelope-velocity and --envelope-acceleration.
    #[arg(long, allow_negative_numbers = true)]
    pub compliance_envelope: Option<f64>,
    /// gamma_ZN: the same pull on the training points (a number >= 0; default 0).
    #[arg(long, allow_negative_numbers = true)]
    pub compliance_data: Option<f64>,
    /// The operating envelope whose grid the compliance uses.
    #[command(flatten)]
    pub envelope: EnvelopeArgs,
    /// PGNN-II: penalize the differences of the collinear pairs' physical weights (r(t),
    /// r(t-1); dr(t), dr(t-1); sign dr(t), sign dr(t-1)) with weight KAPPA >= 0.
    #[arg(long, value_name = "KAPPA", allow_negative_numbers = true)]
    pub pair_penalty: Option<f64>,
}

impl ComplianceArgs {
    /// The compliance asked for (`None` without a gamma > 0); the stroke from `data` when
    /// `--envelope-position` is not given.
    pub fn compliance(&self, data: &IoData) -> Result<Option<Compliance>, String> {
        let gamma_envelope = self.compliance_envelope.unwrap_or(0.0);
        let gamma_data = self.compliance_data.unwrap_or(0.0);
        let off = gamma_envelope == 0.0 && gamma_data == 0.0;
        let Some(envelope) =
            self.envelope
                .envelope(!off, "--compliance-envelope / --compliance-data", || {
                    stroke(data)
                })?
        else {
            return Ok(None);
        };
        let c = Compliance {
            gamma_data,
            gamma_envelope,
            envelope,
        };
        c.validate().map_err(|e| e.to_string())?;
        Ok(Some(c))
    }
}

impl ComplianceArgs {
    /// `--pair-penalty`, checked against `kind`.
    pub fn pair_penalty_for(&self, kind: pgnn_network::Kind) -> Result<Option<f64>, String> {
        let Some(k) = self.pair_penalty else {
            return Ok(None);
        };
        if !(k >= 0.0 && k.is_finite()) {
            return Err(format!(
                "--pair-penalty must be a finite number >= 0, got {k}"
            ));
        }
        if !kind.has_physics_layer() {
            return Err(format!(
                "--pair-penalty needs the physics layer of PGNN-II (--kind pgnn2), not {}",
                kind.name()
            ));
        }
        Ok(Some(k))
    }
}

/// The positions the data cover, `[min, max]` of `y`.
fn stroke(data: &IoData) -> [f64; 2] {
    let lo = data.y.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = data.y.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    [lo, hi]
}

/// What the summary says about the pair penalty.
pub fn describe_pairs(kappa: f64) -> String {
    format!("pair penalty: kappa {kappa:e} on the collinear pairs' weight differences\n")
}

/// What the summary says about the compliance.
pub fn describe(c: &Compliance) -> String {
    format!(
        "compliance: gamma_ZE {:e} on the envelope (|v| <= {} m/s, |a| <= {} m/s^2, positions {} .. {} m), gamma_ZN {:e}\n",
        c.gamma_envelope,
        c.envelope.velocity,
        c.envelope.acceleration,
        c.envelope.position[0],
        c.envelope.position[1],
        c.gamma_data
    )
}
