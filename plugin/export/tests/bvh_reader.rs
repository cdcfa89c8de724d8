//! A small BVH reader for the tests, written from the format's description rather than
//! from the writer: joints, offsets, channels, end sites and motion, and forward
//! kinematics (position channels replace the offset; rotations apply in channel order).

use glam::{DQuat, DVec3};

/// One channel of a joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Channel {
    Position(usize),
    Rotation(usize),
}

#[derive(Clone, Debug)]
pub struct BvhJoint {
    pub name: String,
    pub parent: Option<usize>,
    pub offset: DVec3,
    pub channels: Vec<Channel>,
    /// The `End Site` offset of a leaf.
    pub end_site: Option<DVec3>,
    /// Index of the joint's first value on a motion line.
    first_value: usize,
}

#[derive(Clone, Debug)]
pub struct Bvh {
    pub joints: Vec<BvhJoint>,
    pub frame_time: f64,
    /// One line of values per frame.
    pub motion: Vec<Vec<f64>>,
}

impl Bvh {
    pub fn parse(text: &str) -> Result<Bvh, String> {
        let mut tokens = text.split_whitespace().peekable();
        let mut next = || tokens.next().ok_or("unexpected end of file".to_string());
        let number = |t: &str| t.parse::<f64>().map_err(|_| format!("not a number: {t}"));
        if next()? != "HIERARCHY" {
            return Err("no HIERARCHY".into());
        }
        let mut joints: Vec<BvhJoint> = Vec::new();
        // Open braces: Some(joint) for a joint, None for an end site.
        let mut stack: Vec<Option<usize>> = Vec::new();
        let mut values = 0;
        loop {
            let token = next()?;
            match token {
                "ROOT" | "JOINT" => {
                    let name = next()?.to_string();
                    let parent = stack.iter().rev().find_map(|s| *s);
                    if (token == "ROOT") != stack.is_empty() {
                        return Err(format!("{token} {name} at the wrong depth"));
                    }
                    if next()? != "{" || next()? != "OFFSET" {
                        return Err(format!("{name}: expected {{ OFFSET"));
                    }
                    let offset = DVec3::new(number(next()?)?, number(next()?)?, number(next()?)?);
                    if next()? != "CHANNELS" {
                        return Err(format!("{name}: expected CHANNELS"));
                    }
                    let count: usize = next()?.parse().map_err(|_| "bad channel count")?;
                    let mut channels = Vec::with_capacity(count);
                    for _ in 0..count {
                        let c = next()?;
                        let axis = match &c[..1] {
                            "X" => 0,
                            "Y" => 1,
                            "Z" => 2,
                            _ => return Err(format!("bad channel {c}")),
                        };
                        channels.push(match &c[1..] {
                            "position" => Channel::Position(axis),
                            "rotation" => Channel::Rotation(axis),
                            _ => return Err(format!("bad channel {c}")),
                        });
                    }
                    stack.push(Some(joints.len()));
                    joints.push(BvhJoint { name, parent, offset, channels, end_site: None, first_value: values });
                    values += count;
                }
                "End" => {
                    let leaf = stack.last().copied().flatten().ok_or("End Site outside a joint")?;
                    if next()? != "Site" || next()? != "{" || next()? != "OFFSET" {
                        return Err("expected Site { OFFSET".into());
                    }
                    joints[leaf].end_site = Some(DVec3::new(number(next()?)?, number(next()?)?, number(next()?)?));
                    stack.push(None);
                }
                "}" => {
                    stack.pop().ok_or("unbalanced }")?;
                }
                "MOTION" => break,
                other => return Err(format!("unexpected {other}")),
            }
        }
        if !stack.is_empty() {
            return Err("unclosed joint".into());
        }
        if next()? != "Frames:" {
            return Err("expected Frames:".into());
        }
        let frames: usize = next()?.parse().map_err(|_| "bad frame count")?;
        if next()? != "Frame" || next()? != "Time:" {
            return Err("expected Frame Time:".into());
        }
        let frame_time = number(next()?)?;
        let line_count = text.lines().skip_while(|l| !l.starts_with("Frame Time:")).skip(1).count();
        if line_count != frames {
            return Err(format!("{line_count} motion lines for {frames} frames"));
        }
        let mut motion = Vec::with_capacity(frames);
        for line in text.lines().skip_while(|l| !l.starts_with("Frame Time:")).skip(1) {
            let row = line.split_whitespace().map(number).collect::<Result<Vec<_>, _>>()?;
            if row.len() != values {
                return Err(format!("a motion line has {} values, not {values}", row.len()));
            }
            motion.push(row);
        }
        Ok(Bvh { joints, frame_time, motion })
    }

    /// The `k`-th channel value of `joint` at `frame`.
    pub fn value(&self, frame: usize, joint: usize, k: usize) -> f64 {
        self.motion[frame][self.joints[joint].first_value + k]
    }

    /// A joint's transform in its parent's frame at `frame`.
    pub fn local(&self, frame: usize, joint: usize) -> (DVec3, DQuat) {
        let j = &self.joints[joint];
        let row = &self.motion[frame][j.first_value..j.first_value + j.channels.len()];
        let (mut translation, mut rotation) = (j.offset, DQuat::IDENTITY);
        for (channel, value) in j.channels.iter().zip(row) {
            match *channel {
                Channel::Position(axis) => translation[axis] = *value,
                Channel::Rotation(axis) => {
                    let angle = value.to_radians();
                    let r = [DQuat::from_rotation_x, DQuat::from_rotation_y, DQuat::from_rotation_z][axis](angle);
                    rotation *= r;
                }
            }
        }
        (translation, rotation)
    }

    /// Every joint's stage-space position and rotation at `frame`.
    pub fn world(&self, frame: usize) -> Vec<(DVec3, DQuat)> {
        let mut world: Vec<(DVec3, DQuat)> = Vec::with_capacity(self.joints.len());
        for (i, joint) in self.joints.iter().enumerate() {
            let (t, r) = self.local(frame, i);
            world.push(match joint.parent {
                Some(p) => (world[p].0 + world[p].1 * t, world[p].1 * r),
                None => (t, r),
            });
        }
        world
    }
}
