//! The station assembled: the arm behind its guard and supervisor, the hand in contact physics
//! on its flange, the devices, the objects and the operator (or a recording's readings).

use super::*;

/// Assemble the scenario for `seed` with its simulated operator, its devices failing as
/// `faults` say, its arm driven by `arms`' driver (the simulated TX60 by default).
pub fn assemble(
    s: &ArmHandScenario,
    seed: u64,
    faults: &Faults,
    arms: &ArmDrivers,
) -> Result<ArmHand> {
    assemble_inputs(s, seed, faults, arms, None)
}

/// [`assemble`], `recorded` replacing the simulated operator with a recording's device
/// readings (a replay).
pub(super) fn assemble_inputs(
    s: &ArmHandScenario,
    seed: u64,
    faults: &Faults,
    arms: &ArmDrivers,
    recorded: Option<Box<replay::Recorded>>,
) -> Result<ArmHand> {
    faults
        .check(&DEVICES.0, &DEVICES.1)
        .map_err(anyhow::Error::msg)?;
    let dt = 1.0 / s.control.rate_hz;
    let parts = s.hand_parts()?;
    let model: HandModel = parts.model;
    let selected = parts
        .preshapes
        .shapes
        .iter()
        .position(|p| p.name == s.hand.preshape)
        .context("`hand.preshape`")?;
    let preshape = parts.preshapes.shapes[selected].clone();
    let chain = Chain::from_urdf(URDF, BASE, TIP)?;
    let objects = s.task.objects()?;
    let frame = plan::grasp_frame(s, &model, &preshape)?;
    let w = waypoints(s, (&preshape, selected), &objects, frame);
    let base = base_in_world(s);
    // The start configuration: the palm at the start pose.
    let ik = DlsIk::default().solve_multi(
        &chain,
        &(base.inverse() * w.start),
        &[deg6(s.arm.ik_start_deg)],
        0,
        seed,
    );
    if !ik.converged {
        bail!(
            "the arm cannot reach the start pose above the object ({:.1} mm, {:.2} deg off): move `arm.base` or the object",
            ik.residual_m * 1e3,
            ik.residual_rad.to_degrees()
        );
    }
    let home = ik.q;
    let (guard, tray) = guard(s, home)?;
    let lim = chain.limits().to_vec();
    let a = &s.arm;
    let limits = ArmLimits::new(
        SVector::from_fn(|j, _| lim[j].lower),
        SVector::from_fn(|j, _| lim[j].upper),
        SVector::from_fn(|j, _| lim[j].velocity),
        deg6(a.acceleration_limit_deg_s2),
    )?;
    let slot = ArmSlot {
        index: 0,
        name: "arm",
        home,
        chain: &chain,
    };
    let driver = FaultyArm::new(arms.make(&slot, || tx60(home, &chain))?, faults.plan("arm"));
    let arm = Supervisor::new(driver, limits, dt, s.control.watchdog_s)?;
    let m = &s.spacemouse;
    let filter = Butterworth::lowpass(m.filter_order, m.cutoff_hz, s.control.rate_hz)
        .context("`[spacemouse]`")?;
    let servo = PoseServo::new(
        0,
        chain.clone(),
        arm,
        &PoseServoConfig {
            base_in_world: base,
            camera_yaw_deg: 0.0,
            scale: 1.0,
            speed_rad_s: a.speed_deg_s.to_radians(),
            acceleration: deg6(a.acceleration_limit_deg_s2),
            dt,
            filter,
            ik_iterations: 8,
            trace: std::env::var_os("GAUNTLET_TRACE").is_some(),
        },
    );
    let puck = PuckParams {
        deadband: m.dead_band,
        max_linear_m_s: m.translation_m_s,
        max_angular_rad_s: m.rotation_rad_s,
        dominant_axis: m.dominant_axis,
        ..PuckParams::default()
    };
    puck.check()
        .map_err(|e| anyhow::anyhow!("`[spacemouse]`: {e}"))?;
    let operator = Operator::new(s, w.plan.clone(), &parts.map, &preshape, puck, seed)?;
    // The hand starts under full teleoperation, following the operator's open hand.
    let mut start_posture = vec![0.0; model.dofs()];
    let mut map = parts.map;
    map.apply(operator.relaxed(), &mut start_posture)?;
    let tip_errors = map.tip_errors().map(|_| summary::TipErrors::default());
    let mut scene = Scene::new(&model, &w.start, &start_posture, &objects, dt)?;
    furnish(s, &objects, &mut scene)?;
    let mut control = HandControl::new(&model, GraspParams::embedded(), dt, &start_posture)?;
    control.set_follow(&start_posture)?;
    control.teleoperate();
    let n = model.dofs();
    let inputs = match recorded {
        Some(r) => Inputs::Recorded(r),
        None => Inputs::Operator(
            Box::new(operator),
            Box::new(DeviceFaults::new(faults).map_err(anyhow::Error::msg)?),
        ),
    };
    Ok(ArmHand {
        servo,
        guard,
        chain,
        scene,
        control,
        map,
        preshapes: parts.preshapes.shapes,
        selected,
        puck,
        target: TcpTarget::new(w.start),
        inputs,
        pending: Readings {
            puck: None,
            glove: None,
        },
        haptics: CyberGraspDouble::default(),
        follow: vec![0.0; n],
        grav: vec![0.0; n],
        torque: vec![0.0; n],
        buttons: [false; BUTTONS],
        axes: [0.0; 6],
        glove_t: 0.0,
        puck_t: None,
        lost: None,
        camera: camera::CameraRule::default(),
        shown: None,
        counts: HandCounts::default(),
        results: Vec::new(),
        hold: [
            vec![summary::Moments::default(); n],
            vec![summary::Moments::default(); n],
        ],
        switched: Vec::new(),
        peak_haptic: [0.0; 5],
        tip_errors,
        physics_us: Distribution::new(),
        plan: w.plan.iter().map(|p| p.0).collect(),
        state: Vec::with_capacity(3 * n),
        dt,
        watchdog_s: s.control.watchdog_s,
        time_limit_s: s.time_limit_s,
        goals: plan::goals(s, &objects),
        supports: (0..objects.len())
            .map(|k| match (s.task.kind, k.checked_sub(1)) {
                (config::TaskKind::Tower, Some(below)) => Support::Object(below),
                (config::TaskKind::Drawer, _) => Support::Tray,
                _ => Support::Table,
            })
            .collect(),
        objects,
        drawn_max_m: 0.0,
        tray,
    })
}
