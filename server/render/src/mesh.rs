//! Triangle meshes loaded from the OBJ files under `assets/meshes/`
//! (compiled into the binary with `include_str!`).
//!
//! Only the subset the generator (`server/render/tools/gen_meshes.py`)
//! writes is read: `v x y z`, `vn x y z`, `f a//n b//n c//n` (triangles) and
//! `usemtl name`, which tags every following face with a part name.

use crate::math::{V3, v3};

/// Vehicle mesh in the body frame B (b1 forward, b2 left, b3 up), metres.
pub(crate) const QUADROTOR_X_OBJ: &str = include_str!("../../../assets/meshes/quadrotor_x.obj");
/// Unit arrow parts along +z (`shaft`: cylinder, `head`: cone).
pub(crate) const ARROW_OBJ: &str = include_str!("../../../assets/meshes/arrow.obj");

/// One flat-shaded triangle of a named part.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tri {
    pub p: [V3; 3],
    pub n: V3,
    pub part: usize,
}

/// A mesh: triangles and the part names their `part` indexes.
#[derive(Debug, Clone)]
pub(crate) struct Mesh {
    pub parts: Vec<String>,
    pub tris: Vec<Tri>,
}

impl Mesh {
    /// Parses the OBJ subset described in the module doc.
    pub fn parse_obj(text: &str) -> Result<Mesh, String> {
        let mut pos: Vec<V3> = Vec::new();
        let mut nrm: Vec<V3> = Vec::new();
        let mut parts: Vec<String> = vec!["default".to_owned()];
        let mut part = 0;
        let mut tris = Vec::new();
        for (line_no, line) in text.lines().enumerate() {
            let err = |what: &str| format!("line {}: {what}: {line:?}", line_no + 1);
            let mut it = line.split_whitespace();
            match it.next() {
                Some("v") | Some("vn") => {
                    let is_v = line.starts_with("v ");
                    let xyz: Vec<f64> = it
                        .map(str::parse)
                        .collect::<Result<_, _>>()
                        .map_err(|_| err("bad number"))?;
                    if xyz.len() != 3 {
                        return Err(err("expected 3 coordinates"));
                    }
                    let p = v3(xyz[0], xyz[1], xyz[2]);
                    if is_v { pos.push(p) } else { nrm.push(p) }
                }
                Some("usemtl") => {
                    let name = it.next().ok_or_else(|| err("usemtl without a name"))?;
                    part = match parts.iter().position(|p| p == name) {
                        Some(i) => i,
                        None => {
                            parts.push(name.to_owned());
                            parts.len() - 1
                        }
                    };
                }
                Some("f") => {
                    let mut p = [V3::ZERO; 3];
                    let mut n = V3::ZERO;
                    let corners: Vec<&str> = it.collect();
                    if corners.len() != 3 {
                        return Err(err("only triangles are supported"));
                    }
                    for (k, c) in corners.iter().enumerate() {
                        let mut idx = c.split('/');
                        let vi: usize = idx
                            .next()
                            .and_then(|s| s.parse().ok())
                            .ok_or_else(|| err("bad vertex index"))?;
                        p[k] = *pos
                            .get(vi.wrapping_sub(1))
                            .ok_or_else(|| err("vertex index out of range"))?;
                        if let Some(ni) = idx.nth(1).and_then(|s| s.parse::<usize>().ok()) {
                            n = *nrm
                                .get(ni.wrapping_sub(1))
                                .ok_or_else(|| err("normal index out of range"))?;
                        }
                    }
                    let face_n = (p[1] - p[0]).cross(p[2] - p[0]).normalized_or(V3::Z);
                    let n = n.normalized_or(face_n);
                    tris.push(Tri { p, n, part });
                }
                _ => {}
            }
        }
        Ok(Mesh { parts, tris })
    }

    /// Index of the part called `name`, if any.
    pub fn part(&self, name: &str) -> Option<usize> {
        self.parts.iter().position(|p| p == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadrotor_mesh_has_all_parts_and_crazyflie_size() {
        let m = Mesh::parse_obj(QUADROTOR_X_OBJ).unwrap();
        for name in ["body", "arm", "motor", "rotor_front", "rotor_rear", "nose"] {
            assert!(m.part(name).is_some(), "missing part {name}");
        }
        let (mut lo, mut hi) = (v3(1.0, 1.0, 1.0), v3(-1.0, -1.0, -1.0));
        for t in &m.tris {
            for p in t.p {
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        // X layout: rotor centres at 0.0325 m per axis plus a 0.0225 m disc.
        let half = 0.046 / 2f64.sqrt() + 0.0225;
        assert!(
            (hi.x - half).abs() < 1e-3 && (lo.x + half).abs() < 1e-3,
            "{lo:?} {hi:?}"
        );
        assert!((hi.y - half).abs() < 1e-3 && (lo.y + half).abs() < 1e-3);
        // Front rotors sit at b1 > 0.
        let front = m.part("rotor_front").unwrap();
        assert!(
            m.tris
                .iter()
                .filter(|t| t.part == front)
                .all(|t| t.p.iter().all(|p| p.x > 0.0))
        );
    }

    #[test]
    fn arrow_mesh_is_unit_sized() {
        let m = Mesh::parse_obj(ARROW_OBJ).unwrap();
        assert!(m.part("shaft").is_some() && m.part("head").is_some());
        for t in &m.tris {
            for p in t.p {
                assert!((-1e-9..=1.0 + 1e-9).contains(&p.z));
            }
        }
    }

    #[test]
    fn malformed_obj_is_an_error() {
        assert!(Mesh::parse_obj("v 1 2\n").is_err());
        assert!(Mesh::parse_obj("v 0 0 0\nf 1 2 3\n").is_err());
        assert!(Mesh::parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3 4\n").is_err());
    }
}
