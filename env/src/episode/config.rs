//! [`EnvConfig`]: the one settings object of an environment, from the Python
//! constructor down to the episode: which episodes it starts ([`Kind`]), the
//! observation resolution and arrays ([`ObsKeys`]), the step limit, the floorplan
//! pool, the flat-action target slots, whether resets generate a dialog and
//! whether success ends the episode.
//!
//! Invariant: [`EnvConfig::validate`] accepts exactly the configs an episode can
//! run (resolution in 1..=4096, `max_steps` in 1..=1000, slots in 0..=64, a
//! non-empty pool of known floorplans); its errors name what is allowed.
//! Episodes validate their config when they are built.

use crate::scene;
use crate::sim::MAX_STEPS;

/// Largest observation side.
pub const MAX_RES: usize = 4096;
/// Most flat-action target slots.
pub const MAX_SLOTS: usize = 64;

/// Which episodes an environment starts on a plain reset.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A TEACh task in a generated home, with a generated dialog.
    Household,
    /// Pick up the object the expert walked the agent up to.
    Pickup,
}

impl Kind {
    /// Every kind.
    pub const ALL: [Kind; 2] = [Kind::Household, Kind::Pickup];

    /// Its name in the Python API.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Household => "household",
            Kind::Pickup => "pickup",
        }
    }

    /// The kind of a name.
    pub fn from_name(name: &str) -> Result<Kind, ConfigError> {
        Kind::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .ok_or_else(|| ConfigError::Kind(name.to_string()))
    }
}

/// Which observation arrays an episode produces.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ObsKeys {
    /// RGB uint8 HxWx3.
    pub rgb: bool,
    /// Depth float32 HxW (metres, clamped to [`super::MAX_DEPTH`]).
    pub depth: bool,
    /// Instance ids int32 HxW.
    pub instance: bool,
    /// Class ids int32 HxW (object type id + 1, 0 = nothing).
    pub semantic: bool,
    /// Pose float32 (5,): x, z metres, heading, pitch degrees, holding (0/1).
    pub pose: bool,
}

impl ObsKeys {
    /// The observation names, in the order of the arrays.
    pub const NAMES: [&'static str; 5] = ["rgb", "depth", "instance", "semantic", "pose"];

    /// The keys of a list of names (at least one, each of [`ObsKeys::NAMES`]).
    pub fn from_names<S: AsRef<str>>(names: &[S]) -> Result<ObsKeys, ConfigError> {
        let mut k = ObsKeys::default();
        for n in names {
            match n.as_ref() {
                "rgb" => k.rgb = true,
                "depth" => k.depth = true,
                "instance" => k.instance = true,
                "semantic" => k.semantic = true,
                "pose" => k.pose = true,
                other => return Err(ConfigError::Observation(other.to_string())),
            }
        }
        if k == ObsKeys::default() {
            return Err(ConfigError::NoObservation);
        }
        Ok(k)
    }

    /// Which of [`ObsKeys::NAMES`] are on.
    pub fn flags(&self) -> [bool; 5] {
        [
            self.rgb,
            self.depth,
            self.instance,
            self.semantic,
            self.pose,
        ]
    }

    /// The names that are on, in [`ObsKeys::NAMES`] order.
    pub fn names(&self) -> Vec<&'static str> {
        Self::NAMES
            .into_iter()
            .zip(self.flags())
            .filter_map(|(n, on)| on.then_some(n))
            .collect()
    }

    /// Whether a frame must be rendered.
    pub fn needs_frame(&self) -> bool {
        self.rgb || self.depth || self.instance || self.semantic
    }
}

/// Why a config was refused.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ConfigError {
    /// An unknown env kind.
    #[error("unknown env kind {0:?}: allowed are \"household\", \"pickup\"")]
    Kind(String),
    /// A side outside 1..=4096.
    #[error("invalid resolution {0}x{1}: width and height must be in 1..=4096")]
    Resolution(i64, i64),
    /// An unknown observation name.
    #[error(
        "unknown observation {0:?}: allowed are \"rgb\", \"depth\", \"instance\", \"semantic\", \
         \"pose\""
    )]
    Observation(String),
    /// No observation at all.
    #[error("observations must name at least one of rgb, depth, instance, semantic, pose")]
    NoObservation,
    /// A step limit outside 1..=1000.
    #[error("max_steps must be in 1..=1000, got {0}")]
    MaxSteps(i64),
    /// A slot count outside 0..=64.
    #[error("the number of target slots must be in 0..=64, got {0}")]
    Slots(i64),
    /// An empty floorplan pool.
    #[error("floorplans must not be empty")]
    NoFloorplans,
    /// A floorplan id that does not exist.
    #[error("unknown floorplan {0}: valid ids are 1-30, 201-230, 301-330 and 401-430")]
    Floorplan(i64),
}

/// The settings of an environment (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct EnvConfig {
    /// What a plain reset starts.
    pub kind: Kind,
    /// Observation width in pixels.
    pub width: usize,
    /// Observation height in pixels.
    pub height: usize,
    /// Observation arrays.
    pub obs: ObsKeys,
    /// Truncation limit (at most [`MAX_STEPS`]).
    pub max_steps: u32,
    /// Floorplans drawn from when a reset names none.
    pub floorplans: Vec<u32>,
    /// Flat-action target slots (0 = off).
    pub slots: usize,
    /// Whether Household resets generate the dialog with an expert run.
    pub dialog: bool,
    /// Whether a Household reset that draws its task keeps drawing until the
    /// shortest-path solver completes one (false: the first drawn task is
    /// played, solvable or not, and resets skip the solver unless they write a
    /// dialog).
    pub solvable_only: bool,
    /// Whether meeting the goal terminates the episode (Gymnasium). TEACh's
    /// evaluation sets it to false: only Stop and the limits end an episode, so an
    /// agent can undo its success before it stops.
    pub end_at_success: bool,
}

impl Default for EnvConfig {
    fn default() -> EnvConfig {
        EnvConfig::household()
    }
}

impl EnvConfig {
    /// `hearth/Household-v0`'s defaults: 300 x 300 RGB, 1000 steps, every
    /// floorplan, no slots, generated dialogs.
    pub fn household() -> EnvConfig {
        EnvConfig {
            kind: Kind::Household,
            width: 300,
            height: 300,
            obs: ObsKeys {
                rgb: true,
                ..ObsKeys::default()
            },
            max_steps: MAX_STEPS,
            floorplans: scene::floorplan_ids(),
            slots: 0,
            dialog: true,
            solvable_only: true,
            end_at_success: true,
        }
    }

    /// `hearth/Pickup-v0`'s defaults: 64 x 64 RGB, 20 steps, no dialog generation.
    pub fn pickup() -> EnvConfig {
        EnvConfig {
            kind: Kind::Pickup,
            width: 64,
            height: 64,
            max_steps: 20,
            dialog: false,
            ..EnvConfig::household()
        }
    }

    /// The defaults of `kind`.
    pub fn of_kind(kind: Kind) -> EnvConfig {
        match kind {
            Kind::Household => EnvConfig::household(),
            Kind::Pickup => EnvConfig::pickup(),
        }
    }

    /// TEACh's evaluation: 300 x 300 frames (rgb, depth, instance and semantic
    /// when `frames`, else none), the 1000-step limit, and an episode that only
    /// Stop and the limits end.
    pub fn evaluation(frames: bool) -> EnvConfig {
        let obs = if frames {
            ObsKeys {
                rgb: true,
                depth: true,
                instance: true,
                semantic: true,
                pose: false,
            }
        } else {
            ObsKeys {
                pose: true,
                ..ObsKeys::default()
            }
        };
        EnvConfig {
            obs,
            dialog: false,
            end_at_success: false,
            ..EnvConfig::household()
        }
    }

    /// Checks every field (see the module docs).
    pub fn validate(&self) -> Result<(), ConfigError> {
        let side = 1..=MAX_RES;
        if !side.contains(&self.width) || !side.contains(&self.height) {
            return Err(ConfigError::Resolution(
                self.width as i64,
                self.height as i64,
            ));
        }
        if !(1..=MAX_STEPS).contains(&self.max_steps) {
            return Err(ConfigError::MaxSteps(i64::from(self.max_steps)));
        }
        if self.slots > MAX_SLOTS {
            return Err(ConfigError::Slots(self.slots as i64));
        }
        if self.floorplans.is_empty() {
            return Err(ConfigError::NoFloorplans);
        }
        if let Some(f) = self
            .floorplans
            .iter()
            .find(|f| scene::room_type_of(**f).is_none())
        {
            return Err(ConfigError::Floorplan(i64::from(*f)));
        }
        Ok(())
    }

    /// Sets the resolution from API integers (checked).
    pub fn with_resolution(mut self, width: i64, height: i64) -> Result<EnvConfig, ConfigError> {
        let side = 1..=MAX_RES as i64;
        if !side.contains(&width) || !side.contains(&height) {
            return Err(ConfigError::Resolution(width, height));
        }
        self.width = width as usize;
        self.height = height as usize;
        Ok(self)
    }

    /// Sets the step limit from an API integer (checked).
    pub fn with_max_steps(mut self, max_steps: i64) -> Result<EnvConfig, ConfigError> {
        if !(1..=i64::from(MAX_STEPS)).contains(&max_steps) {
            return Err(ConfigError::MaxSteps(max_steps));
        }
        self.max_steps = max_steps as u32;
        Ok(self)
    }

    /// Sets the target slots from an API integer (checked).
    pub fn with_slots(mut self, slots: i64) -> Result<EnvConfig, ConfigError> {
        if !(0..=MAX_SLOTS as i64).contains(&slots) {
            return Err(ConfigError::Slots(slots));
        }
        self.slots = slots as usize;
        Ok(self)
    }

    /// Sets the floorplan pool from API integers (checked; `None` = all 120).
    pub fn with_floorplans(mut self, ids: Option<&[i64]>) -> Result<EnvConfig, ConfigError> {
        self.floorplans = match ids {
            None => scene::floorplan_ids(),
            Some([]) => return Err(ConfigError::NoFloorplans),
            Some(ids) => ids
                .iter()
                .map(|&f| {
                    u32::try_from(f)
                        .ok()
                        .filter(|f| scene::room_type_of(*f).is_some())
                        .ok_or(ConfigError::Floorplan(f))
                })
                .collect::<Result<_, _>>()?,
        };
        Ok(self)
    }

    /// Number of flat actions: Stop, 8 motions and 8 interactions at the centre,
    /// then 8 interactions per slot.
    pub fn flat_actions(&self) -> usize {
        super::FLAT_FIXED + super::INTERACTIONS.len() * self.slots
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_name_what_is_allowed() {
        for c in [
            EnvConfig::household(),
            EnvConfig::pickup(),
            EnvConfig::evaluation(true),
            EnvConfig::evaluation(false),
        ] {
            c.validate().unwrap();
        }
        let c = EnvConfig::household();
        let e = c.clone().with_resolution(0, 10).unwrap_err();
        assert!(e.to_string().contains("1..=4096"), "{e}");
        let e = c.clone().with_max_steps(1001).unwrap_err();
        assert!(e.to_string().contains("1..=1000"), "{e}");
        let e = c.clone().with_slots(65).unwrap_err();
        assert!(e.to_string().contains("0..=64"), "{e}");
        let e = c.clone().with_floorplans(Some(&[1, 99])).unwrap_err();
        assert_eq!(e, ConfigError::Floorplan(99));
        assert!(e.to_string().contains("401-430"));
        let e = c.clone().with_floorplans(Some(&[])).unwrap_err();
        assert_eq!(e, ConfigError::NoFloorplans);
        let c = c.with_floorplans(Some(&[1, 201])).unwrap();
        assert_eq!(c.floorplans, vec![1, 201]);
        assert!(Kind::from_name("kitchen")
            .unwrap_err()
            .to_string()
            .contains("\"household\", \"pickup\""));
        let k = ObsKeys::from_names(&["pose", "rgb"]).unwrap();
        assert_eq!(k.names(), vec!["rgb", "pose"]);
        assert!(ObsKeys::from_names(&["lidar"])
            .unwrap_err()
            .to_string()
            .contains("\"semantic\""));
        assert_eq!(
            ObsKeys::from_names::<&str>(&[]).unwrap_err(),
            ConfigError::NoObservation
        );
        let mut bad = EnvConfig::pickup();
        bad.max_steps = 0;
        assert_eq!(bad.validate().unwrap_err(), ConfigError::MaxSteps(0));
        assert_eq!(EnvConfig::household().flat_actions(), 17);
    }
}
