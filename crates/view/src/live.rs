//! The live view: a Foxglove WebSocket server fed on the recorder thread with the very messages
//! the recording holds (ROS 2 schemas, CDR), plus the scene drawn from the URDF's shapes, and
//! the camera that follows the active input (seed 001: the world view while the operator drives
//! the arm, the hand-eye view while they drive the gripper or the hand).
//!
//! Open the Foxglove app, connect to `ws://127.0.0.1:8765` (the port is printed), and in the
//! 3-D panel set the display frame to `view`.

use std::collections::HashMap;
use std::sync::Arc;

use anyhow::{Context as _, Result};
use foxglove::messages::{
    Color, CubePrimitive, CylinderPrimitive, FrameTransform, FrameTransforms, Pose, Quaternion,
    SceneEntity, SceneUpdate, SpherePrimitive, Vector3,
};
use foxglove::{Channel, Context, RawChannel, Schema, WebSocketServerHandle};
use gauntlet_record::{JointStateMsg, Mirror};
use nalgebra::{Point3, UnitQuaternion};

/// Which camera the operator sees.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Camera {
    /// The whole workcell (the operator is driving the arm).
    World,
    /// The gripper's surroundings (the operator is driving the gripper).
    HandEye,
}

impl Camera {
    fn name(self) -> &'static str {
        match self {
            Camera::World => "world",
            Camera::HandEye => "hand-eye",
        }
    }
}

/// How long after a gripper command changes the hand-eye view stays on, s.
pub const HAND_EYE_HOLD_S: f64 = 2.0;

/// The camera for a gripper closure history: hand-eye while the gripper moves (closure strictly
/// between open and closed) or within [`HAND_EYE_HOLD_S`] of it having moved.
#[derive(Debug, Clone, Default)]
pub struct ActiveInput {
    last_closure: Option<f64>,
    moved_at: Option<f64>,
}

impl ActiveInput {
    /// Update with the gripper closure at `t` and return the camera.
    pub fn update(&mut self, t: f64, closure: f64) -> Camera {
        if self
            .last_closure
            .is_some_and(|c| (c - closure).abs() > 1e-9)
        {
            self.moved_at = Some(t);
        }
        self.last_closure = Some(closure);
        match self.moved_at {
            Some(m) if t - m <= HAND_EYE_HOLD_S => Camera::HandEye,
            _ => Camera::World,
        }
    }
}

/// A running live view.
pub struct LiveView {
    server: WebSocketServerHandle,
}

impl LiveView {
    /// The server's port.
    pub fn port(&self) -> u16 {
        self.server.port()
    }

    /// What to tell the user: where to connect and which frame to show.
    pub fn banner(&self) -> String {
        format!(
            "live view on ws://127.0.0.1:{} (Foxglove: open connection, Foxglove WebSocket; \
             3-D panel display frame `view`)",
            self.port()
        )
    }

    /// Stop the server.
    pub fn stop(self) {
        self.server.stop().wait_blocking();
    }
}

fn v3(x: f64, y: f64, z: f64) -> Option<Vector3> {
    Some(Vector3 { x, y, z })
}

fn pose(xyz: [f64; 3], rpy: [f64; 3]) -> Option<Pose> {
    let q = UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]);
    Some(Pose {
        position: v3(xyz[0], xyz[1], xyz[2]),
        orientation: Some(Quaternion {
            x: q.i,
            y: q.j,
            z: q.k,
            w: q.w,
        }),
    })
}

fn color(r: f64, g: f64, b: f64, a: f64) -> Option<Color> {
    Some(Color { r, g, b, a })
}

/// A box of the scene drawn in the live view.
#[derive(Debug, Clone)]
pub struct ViewBox {
    /// Its entity id.
    pub id: String,
    /// The frame it is drawn in.
    pub frame: String,
    /// Whether it moves with that frame (an object on `/tf`).
    pub locked: bool,
    /// Centre in that frame, m.
    pub center: [f64; 3],
    /// Full size, m.
    pub size: [f64; 3],
    /// Colour, RGBA 0…1.
    pub rgba: [f64; 4],
}

/// How the live view's `view` frame is placed: the camera the operator is using.
#[derive(Debug, Clone)]
pub enum CameraRule {
    /// Seed 001's switching by active input: over the workcell (`world_at` in `base`) while the
    /// arm is driven, on `tool` while the gripper moves (from `/gripper`) and for
    /// [`HAND_EYE_HOLD_S`] after.
    ActiveInput {
        /// The robot's base frame.
        base: String,
        /// Where the world view looks, in `base`.
        world_at: [f64; 3],
        /// The tool frame.
        tool: String,
    },
    /// The camera a scenario decided and recorded on `topic` (a joint state: position 1 the
    /// hand-eye view, 0 the world view): over the workcell at `world_at` in `world`, or on
    /// `tool` (seed 001's rule in `arm-hand`).
    Recorded {
        /// The topic of the decision.
        topic: String,
        /// The frame the world view stands in.
        world: String,
        /// Where the world view looks, in `world`.
        world_at: [f64; 3],
        /// The frame the hand-eye view rides on.
        tool: String,
    },
    /// Seed 002's camera switching: the view turns with the camera yaw of the servo's `view`
    /// events on `events` (`gauntlet_msgs/msg/ServoEvent`), at `at` in `parent`.
    ServoView {
        /// The events topic of the arm the operator watches.
        events: String,
        /// The frame the camera stands in.
        parent: String,
        /// Where it looks, in `parent`.
        at: [f64; 3],
        /// The yaw before any event, deg.
        yaw_deg: f64,
    },
}

/// What the live view draws besides the recorded messages: the robots from their URDFs (each
/// link locked to its frame on `/tf`, named with the robot's prefix), boxes and markers, and
/// the camera.
#[derive(Debug, Clone)]
pub struct Scene {
    /// Each robot's URDF and the prefix of its frames.
    pub robots: Vec<(String, String)>,
    /// Boxes.
    pub boxes: Vec<ViewBox>,
    /// Where the camera is.
    pub camera: CameraRule,
}

impl Scene {
    /// Seed 000's workcell: one robot, a table under the object, the object (on frame
    /// `object`) and a marker at the target.
    pub fn single(urdf: &str, object: Point3<f64>, target: Point3<f64>) -> Self {
        const OBJECT: f64 = 0.04;
        let table_top = object.z - OBJECT / 2.0;
        let b = |id: &str, frame: &str, locked, center, size, rgba| ViewBox {
            id: id.into(),
            frame: frame.into(),
            locked,
            center,
            size,
            rgba,
        };
        Self {
            robots: vec![(urdf.to_owned(), String::new())],
            boxes: vec![
                b(
                    "table",
                    "base_link",
                    false,
                    [0.2, 0.0, table_top - 0.02],
                    [1.2, 1.0, 0.04],
                    [0.6, 0.45, 0.3, 1.0],
                ),
                b(
                    "object",
                    "object",
                    true,
                    [0.0; 3],
                    [OBJECT; 3],
                    [0.85, 0.2, 0.2, 1.0],
                ),
                b(
                    "target",
                    "base_link",
                    false,
                    [target.x, target.y, target.z],
                    [0.02; 3],
                    [0.2, 0.8, 0.3, 0.6],
                ),
            ],
            camera: CameraRule::ActiveInput {
                base: "base_link".into(),
                world_at: [0.25, 0.0, 0.1],
                tool: "tcp".into(),
            },
        }
    }

    /// The scene as a Foxglove scene update.
    pub fn update(&self) -> Result<SceneUpdate> {
        let mut entities = Vec::new();
        for (urdf, prefix) in &self.robots {
            entities.extend(robot_entities(urdf, prefix)?);
        }
        for b in &self.boxes {
            entities.push(SceneEntity {
                frame_id: b.frame.clone(),
                id: b.id.clone(),
                frame_locked: b.locked,
                cubes: vec![CubePrimitive {
                    pose: pose(b.center, [0.0; 3]),
                    size: v3(b.size[0], b.size[1], b.size[2]),
                    color: color(b.rgba[0], b.rgba[1], b.rgba[2], b.rgba[3]),
                }],
                ..SceneEntity::default()
            });
        }
        Ok(SceneUpdate {
            deletions: Vec::new(),
            entities,
        })
    }
}

/// A robot's links as scene entities, from the URDF's visual shapes (collision shapes where a
/// link has no visual), each locked to its link's frame (`prefix` + link name).
pub fn robot_entities(urdf: &str, prefix: &str) -> Result<Vec<SceneEntity>> {
    let robot = urdf_rs::read_from_string(urdf).context("robot description for the live view")?;
    let mut entities = Vec::new();
    for link in &robot.links {
        let mut e = SceneEntity {
            frame_id: format!("{prefix}{}", link.name),
            id: format!("{prefix}link/{}", link.name),
            frame_locked: true,
            ..SceneEntity::default()
        };
        let shapes: Vec<(&urdf_rs::Pose, &urdf_rs::Geometry)> = if link.visual.is_empty() {
            link.collision
                .iter()
                .map(|c| (&c.origin, &c.geometry))
                .collect()
        } else {
            link.visual
                .iter()
                .map(|v| (&v.origin, &v.geometry))
                .collect()
        };
        for (origin, geometry) in shapes {
            let p = pose(*origin.xyz, *origin.rpy);
            let c = color(0.55, 0.62, 0.72, 1.0);
            match geometry {
                urdf_rs::Geometry::Box { size } => e.cubes.push(CubePrimitive {
                    pose: p,
                    size: v3(size[0], size[1], size[2]),
                    color: c,
                }),
                urdf_rs::Geometry::Cylinder { radius, length }
                | urdf_rs::Geometry::Capsule { radius, length } => {
                    e.cylinders.push(CylinderPrimitive {
                        pose: p,
                        size: v3(2.0 * radius, 2.0 * radius, *length),
                        bottom_scale: 1.0,
                        top_scale: 1.0,
                        color: c,
                    })
                }
                urdf_rs::Geometry::Sphere { radius } => e.spheres.push(SpherePrimitive {
                    pose: p,
                    size: v3(2.0 * radius, 2.0 * radius, 2.0 * radius),
                    color: c,
                }),
                // Meshes need the mesh files; Gauntlet's descriptions use primitives.
                urdf_rs::Geometry::Mesh { .. } => {}
            }
        }
        entities.push(e);
    }
    Ok(entities)
}

/// Feeds the server from the recorder thread.
struct FoxgloveMirror {
    ctx: Arc<Context>,
    channels: HashMap<String, Arc<RawChannel>>,
    scene: Channel<SceneUpdate>,
    scene_msg: SceneUpdate,
    view_tf: Channel<FrameTransforms>,
    view: Arc<RawChannel>,
    rule: CameraRule,
    active: ActiveInput,
    camera: Option<Camera>,
    /// The servo's camera yaw, deg (`CameraRule::ServoView`).
    yaw_deg: Option<f64>,
    description: Option<Vec<u8>>,
    last_refresh_ns: Option<u64>,
}

impl FoxgloveMirror {
    /// Place the `view` frame: in `parent` at `at`, turned by `yaw` (rad); say which camera on
    /// `/view`.
    fn place_view(
        &mut self,
        parent: &str,
        at: [f64; 3],
        yaw: f64,
        camera: &str,
        input: &str,
        ns: u64,
    ) {
        let q = UnitQuaternion::from_euler_angles(0.0, 0.0, yaw);
        self.view_tf.log(&FrameTransforms {
            transforms: vec![FrameTransform {
                timestamp: None,
                parent_frame_id: parent.into(),
                child_frame_id: "view".into(),
                translation: v3(at[0], at[1], at[2]),
                rotation: Some(Quaternion {
                    x: q.i,
                    y: q.j,
                    z: q.k,
                    w: q.w,
                }),
            }],
        });
        let json = format!(
            "{{\"t\":{},\"camera\":\"{camera}\",\"active_input\":\"{input}\"}}",
            gauntlet_core::clock::seconds(ns),
        );
        self.view.log(json.as_bytes());
    }

    /// Place the current camera (if one is known yet): the world view looks at `world_at` in
    /// `world`; the hand-eye view rides on `tool`, the operator driving `hand_input`.
    fn place_camera(
        &mut self,
        world: &str,
        world_at: [f64; 3],
        tool: &str,
        hand_input: &str,
        ns: u64,
    ) {
        let Some(camera) = self.camera else { return };
        let (parent, at, input) = match camera {
            Camera::World => (world, world_at, "arm"),
            Camera::HandEye => (tool, [0.0; 3], hand_input),
        };
        self.place_view(parent, at, 0.0, camera.name(), input, ns);
    }

    /// Publish the current camera (if one is known yet).
    fn publish_view(&mut self, ns: u64) {
        match self.rule.clone() {
            CameraRule::ActiveInput {
                base,
                world_at,
                tool,
            } => self.place_camera(&base, world_at, &tool, "gripper", ns),
            CameraRule::Recorded {
                world,
                world_at,
                tool,
                ..
            } => self.place_camera(&world, world_at, &tool, "hand", ns),
            CameraRule::ServoView {
                parent,
                at,
                yaw_deg,
                ..
            } => {
                let yaw = self.yaw_deg.unwrap_or(yaw_deg);
                let name = format!("yaw {yaw:.0} deg");
                self.place_view(&parent, at, yaw.to_radians(), &name, "arm", ns);
            }
        }
    }

    /// Follow the operator's camera from the recorded messages.
    fn follow(&mut self, topic: &str, ns: u64, data: &[u8]) {
        match &self.rule {
            CameraRule::ActiveInput { .. } => {
                if topic == "/gripper"
                    && let Ok(g) = JointStateMsg::decode(data)
                    && let Some(closure) = g.position.first()
                {
                    let camera = self
                        .active
                        .update(gauntlet_core::clock::seconds(ns), *closure);
                    if self.camera != Some(camera) {
                        self.camera = Some(camera);
                        self.publish_view(ns);
                    }
                }
            }
            CameraRule::Recorded { topic: decided, .. } => {
                if topic == decided
                    && let Ok(j) = JointStateMsg::decode(data)
                    && let Some(v) = j.position.first()
                {
                    self.camera = Some(if *v > 0.5 {
                        Camera::HandEye
                    } else {
                        Camera::World
                    });
                    self.publish_view(ns);
                }
            }
            CameraRule::ServoView { events, .. } => {
                if topic == events
                    && let Ok(e) = gauntlet_record::EventMsg::decode(data)
                    && e.event == "view"
                {
                    self.yaw_deg = Some(e.camera_yaw_deg);
                    self.publish_view(ns);
                }
            }
        }
    }
}

impl Mirror for FoxgloveMirror {
    fn channel(&mut self, topic: &str, schema: &str, definition: &str) {
        let built = self
            .ctx
            .channel_builder(topic)
            .message_encoding("cdr")
            .schema(Schema::new(
                schema.to_owned(),
                "ros2msg",
                definition.as_bytes().to_vec(),
            ))
            .build_raw();
        if let Ok(c) = built {
            self.channels.insert(topic.to_owned(), c);
        }
    }

    fn message(&mut self, topic: &str, ns: u64, data: &[u8]) {
        if let Some(c) = self.channels.get(topic) {
            c.log(data);
        }
        if topic == gauntlet_record::topic::ROBOT_DESCRIPTION {
            self.description = Some(data.to_vec());
        }
        self.follow(topic, ns, data);
        // Once a second of run time: the scene, the description and the view again, for
        // viewers that connected late.
        if self.last_refresh_ns.is_none_or(|l| ns >= l + 1_000_000_000) {
            self.last_refresh_ns = Some(ns);
            self.scene.log(&self.scene_msg);
            if let (Some(d), Some(c)) = (
                &self.description,
                self.channels.get(gauntlet_record::topic::ROBOT_DESCRIPTION),
            ) {
                c.log(d);
            }
            self.publish_view(ns);
        }
    }
}

/// Start a live view server on `host:port` (port 0: any free port) drawing `scene`.
pub fn start(host: &str, port: u16, scene: Scene) -> Result<(LiveView, Box<dyn Mirror>)> {
    let ctx = Context::new();
    let server = ctx
        .websocket_server()
        .name(format!("Gauntlet {}", env!("CARGO_PKG_VERSION")))
        .bind(host, port)
        .start_blocking()
        .with_context(|| format!("starting the live view server on {host}:{port}"))?;
    let scene_channel = ctx.channel_builder("/scene").build::<SceneUpdate>();
    let view_tf = ctx.channel_builder("/view/tf").build::<FrameTransforms>();
    let view = ctx
        .channel_builder("/view")
        .message_encoding("json")
        .schema(Schema::new(
            "gauntlet.View",
            "jsonschema",
            br#"{"type":"object","properties":{"t":{"type":"number"},"camera":{"type":"string"},"active_input":{"type":"string","enum":["arm","gripper","hand"]}}}"#.to_vec(),
        ))
        .build_raw()
        .context("live view channel /view")?;
    let mirror = FoxgloveMirror {
        ctx,
        channels: HashMap::new(),
        scene: scene_channel,
        scene_msg: scene.update()?,
        view_tf,
        view,
        rule: scene.camera,
        active: ActiveInput::default(),
        camera: None,
        yaw_deg: None,
        description: None,
        last_refresh_ns: None,
    };
    Ok((LiveView { server }, Box::new(mirror)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_camera_follows_the_active_input() {
        let mut a = ActiveInput::default();
        assert_eq!(a.update(0.0, 0.0), Camera::World);
        assert_eq!(a.update(1.0, 0.0), Camera::World);
        assert_eq!(a.update(1.1, 0.3), Camera::HandEye);
        assert_eq!(a.update(1.2, 1.0), Camera::HandEye);
        assert_eq!(a.update(1.2 + HAND_EYE_HOLD_S - 0.01, 1.0), Camera::HandEye);
        assert_eq!(a.update(1.3 + HAND_EYE_HOLD_S, 1.0), Camera::World);
    }

    #[test]
    fn the_scene_has_every_link_and_the_workcell() {
        let s = Scene::single(
            include_str!("../../../assets/robots/ur3e_gripper.urdf"),
            Point3::new(0.3, 0.0, 0.05),
            Point3::new(0.3, 0.2, 0.05),
        )
        .update()
        .expect("scene");
        let ids: Vec<&str> = s.entities.iter().map(|e| e.id.as_str()).collect();
        for id in [
            "link/base_link",
            "link/wrist_3_link",
            "table",
            "object",
            "target",
        ] {
            assert!(ids.contains(&id), "{id} missing from {ids:?}");
        }
        let shapes: usize = s
            .entities
            .iter()
            .map(|e| e.cubes.len() + e.cylinders.len() + e.spheres.len())
            .sum();
        assert!(shapes >= 10, "{shapes}");
    }
}
