//! Building a workcell: simulated (the hand model, its adapter or the caller's, the object on
//! its tray) or in front of a real hand's driver.

use engine::HandModel;
use tasklib::adapter::Adapter;
use tasklib::effector::{EffectorLimits, EndEffector, LimitedEffector};

use super::{Hand, Workcell, WorkcellConfig, steps_per_cycle};
use crate::control::Ramp;
use crate::error::Result;
use crate::recovery::Recovery;
use crate::scene::build;

impl Workcell {
    /// The simulated workcell `config` describes: the hand and its adapter, the object at the
    /// adapter's grasp site on its tray, a floor below.
    pub fn new(config: WorkcellConfig) -> Result<Self> {
        let model = engine::builtin::load_hand(&config.hand, &Default::default())?;
        Self::with_model(model, config)
    }

    /// As [`Workcell::new`], for a hand model already loaded from `config.hand`.
    pub fn with_model(model: HandModel, config: WorkcellConfig) -> Result<Self> {
        let adapter = crate::hand::adapter_for(&config.hand, &model, config.hand_toml.as_deref())?;
        Self::with_adapter(model, config, adapter)
    }

    /// As [`Workcell::with_model`], with an adapter of the caller's for the hand (a variant of
    /// the built-in one under study, or one of the caller's own) instead of the one
    /// `config.hand` names.
    pub fn with_adapter(
        model: HandModel,
        config: WorkcellConfig,
        adapter: Box<dyn Adapter>,
    ) -> Result<Self> {
        let (sim, object) = build(&model, adapter.as_ref(), &config)?;
        let hand = Hand::Sim {
            hand: Box::new(LimitedEffector::new(sim, EffectorLimits::default())),
            object,
            offset: 0.0,
        };
        Self::assemble(config, model, adapter, hand)
    }

    /// A workcell whose joint commands go to a real hand's driver `effector` (behind the same
    /// limits); it simulates no object.
    pub fn with_effector(config: WorkcellConfig, effector: Box<dyn EndEffector>) -> Result<Self> {
        let model = engine::builtin::load_hand(&config.hand, &Default::default())?;
        let adapter = crate::hand::adapter_for(&config.hand, &model, config.hand_toml.as_deref())?;
        let hand = Hand::Real(Box::new(LimitedEffector::new(
            effector,
            EffectorLimits::default(),
        )));
        Self::assemble(config, model, adapter, hand)
    }

    fn assemble(
        config: WorkcellConfig,
        model: HandModel,
        adapter: Box<dyn Adapter>,
        hand: Hand,
    ) -> Result<Self> {
        Ok(Self {
            steps: steps_per_cycle(config.physics_dt)?,
            control: config.control,
            ramp: Ramp::default(),
            joint_touch: 0,
            joint_peak: 0.0,
            joint_armed: true,
            hand,
            config,
            model,
            adapter,
            grasping: false,
            recovery: Recovery::None,
            approaching: 0,
            held_input: None,
            placing: 0,
            last: None,
            error: None,
            errors: 0,
            cycles: 0,
            limited: 0,
            held_back: 0,
        })
    }
}
