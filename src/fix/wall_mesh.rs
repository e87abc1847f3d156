//! Sphere-mesh contacts of LIGGGHTS `fix wall/gran ... mesh n_meshes N meshes ID...`: one
//! [`MeshWall`] per mesh, a [`Geometry`] for the wall engine (`crate::wall`), with the contact
//! history of every particle-triangle pair.
//!
//! Each step, for each particle of the group: the triangles whose bounds (grown by the radius)
//! hold its centre are taken in ascending id order (LIGGGHTS's order), and each is resolved by
//! `TriMesh::resolve`. An overlap (distance <= radius) is a contact unless (LIGGGHTS
//! FixContactHistoryMesh::handleContact, `crate::wall::history`) it is a new face contact
//! while a coplanar neighbour of that triangle is already in contact this step; a new face
//! contact inherits the history of a coplanar neighbour it was touching before (a sphere
//! sliding across a seam keeps its spring). Pairs not in contact this step lose their history.
//! The wall is flat for the law (R* = R_i, m* = m_i), its velocity the barycentric mix of the
//! node velocities. A mesh/surface/stress mesh gets each contact's force (and wear) on its
//! triangle (`crate::mesh::stress`).
//!
//! Spatial filter: the triangles are binned by their bounds (grown by the largest radius) on a
//! grid rebuilt each step (the mesh may move), so a particle looks at a few triangles only.
//! To extend (cohesion at a gap, multicontact): the test `deltan <= 0` is where to widen.

use super::mesh_surface::mesh_mut;
use crate::contact::ContactModel;
use crate::context::{Step, View};
use crate::error::Result;
use crate::math::Vec3;
use crate::mesh::stress::Impact;
use crate::mesh::trimesh::TriMesh;
use crate::restart::{Decoder, Encoder};
use crate::wall::{self, Geometry, Laws, Record, Touch, WallHistory};

/// Uniform grid of triangle ids over the mesh bounds.
#[derive(Default)]
struct Bins {
    lo: Vec3,
    inv: f64,
    dims: [usize; 3],
    cells: Vec<Vec<u32>>,
}

impl Bins {
    fn build(&mut self, m: &TriMesh, grow: f64) {
        let n = m.len();
        let (mut lo, mut hi) = (
            Vec3::new(f64::MAX, f64::MAX, f64::MAX),
            -Vec3::new(f64::MAX, f64::MAX, f64::MAX),
        );
        let mut size = 0.0f64;
        for t in 0..n {
            let (a, b) = m.aabb(t);
            for d in 0..3 {
                lo[d] = lo[d].min(a[d]);
                hi[d] = hi[d].max(b[d]);
            }
            size += (b - a).norm();
        }
        for d in 0..3 {
            lo[d] -= grow;
            hi[d] += grow;
        }
        // cells about the mean triangle size, at least 2 radii, at most 64 per side
        let ext = hi - lo;
        let mut cell = (size / n.max(1) as f64).max(2.0 * grow);
        let emax = ext.x.max(ext.y).max(ext.z);
        cell = cell.max(emax / 64.0).max(1e-300);
        self.lo = lo;
        self.inv = 1.0 / cell;
        for d in 0..3 {
            self.dims[d] = ((ext[d] * self.inv).floor() as usize + 1).max(1);
        }
        let total = self.dims[0] * self.dims[1] * self.dims[2];
        self.cells.resize_with(total, Vec::new);
        self.cells.iter_mut().for_each(|c| c.clear());
        for t in 0..n {
            let (a, b) = m.aabb(t);
            let (i0, i1) = (
                self.cell_of(a - Vec3::new(grow, grow, grow)),
                self.cell_of(b + Vec3::new(grow, grow, grow)),
            );
            for z in i0[2]..=i1[2] {
                for y in i0[1]..=i1[1] {
                    for x in i0[0]..=i1[0] {
                        let k = (z * self.dims[1] + y) * self.dims[0] + x;
                        self.cells[k].push(t as u32);
                    }
                }
            }
        }
    }

    #[inline]
    fn cell_of(&self, p: Vec3) -> [usize; 3] {
        let mut c = [0; 3];
        for d in 0..3 {
            let f = ((p[d] - self.lo[d]) * self.inv).floor();
            c[d] = if f <= 0.0 {
                0
            } else {
                (f as usize).min(self.dims[d] - 1)
            };
        }
        c
    }

    /// Triangles that may touch a sphere at p (None outside the grid).
    #[inline]
    fn at(&self, p: Vec3) -> &[u32] {
        for d in 0..3 {
            let f = (p[d] - self.lo[d]) * self.inv;
            if !(0.0..self.dims[d] as f64).contains(&f) {
                return &[];
            }
        }
        let c = self.cell_of(p);
        &self.cells[(c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]]
    }
}

pub struct MeshWall {
    /// The mesh fix (the mesh is in `sim.state.meshes`).
    pub mesh_id: String,
    history: WallHistory,
    bins: Bins,
}

/// The mesh where it is at this step, with its bins.
struct Surface<'a> {
    mesh: &'a TriMesh,
    bins: &'a Bins,
}

impl Geometry for Surface<'_> {
    type Scratch = ();
    const MESH_SEAMS: bool = true;

    fn touches(&self, xi: Vec3, ri: f64, _reach: f64, _: &mut (), out: &mut Vec<Touch>) -> bool {
        for &t in self.bins.at(xi) {
            let t = t as usize;
            let (lo, hi) = self.mesh.aabb(t);
            if (0..3).any(|d| xi[d] < lo[d] - ri || xi[d] > hi[d] + ri) {
                continue;
            }
            let c = self.mesh.resolve(t, ri, xi);
            if c.deltan > 0.0 {
                continue;
            }
            let vn = &self.mesh.vel[t];
            let vwall = vn[0] * c.bary[0] + vn[1] * c.bary[1] + vn[2] * c.bary[2];
            let mut touch = Touch::new(-c.delta, vwall, 0.0, t);
            touch.face = c.face;
            out.push(touch);
        }
        true
    }

    fn coplanar(&self, a: usize, b: usize) -> bool {
        self.mesh.coplanar_node_neighs(a, b)
    }
}

impl MeshWall {
    pub fn new(mesh_id: String, nhist: usize) -> MeshWall {
        MeshWall {
            mesh_id,
            history: WallHistory::new(nhist),
            bins: Bins::default(),
        }
    }

    /// Material type of the mesh.
    pub fn atom_type(&self, sim: &View) -> Result<usize> {
        sim.state
            .meshes
            .get(&self.mesh_id)
            .map(|m| m.atom_type)
            .ok_or_else(|| {
                crate::error::Error::new(format!("fix mesh/surface '{}' was removed", self.mesh_id))
            })
    }

    /// Contacts of the group with this mesh; `laws[type-1]` is the law against the mesh. The
    /// mesh's totals (mesh/surface/stress) get the touching ones.
    pub fn apply(
        &mut self,
        sim: &mut Step,
        group: u32,
        laws: &[ContactModel],
        setup: bool,
    ) -> Result<Vec<Record>> {
        let st = mesh_mut(&mut sim.state.meshes, &self.mesh_id)?;
        let a = &sim.state.atoms;
        let rmax = (0..a.len())
            .filter(|&i| a.mask[i] & group != 0)
            .map(|i| a.radius[i])
            .fold(0.0, f64::max);
        self.bins.build(&st.mesh, rmax);
        let surface = Surface {
            mesh: &st.mesh,
            bins: &self.bins,
        };
        let records = wall::apply(
            &surface,
            Laws::PerType(laws),
            &mut sim.state.atoms,
            group,
            sim.state.dt,
            setup,
            &mut self.history,
        );
        let a = &sim.state.atoms;
        for r in records.iter().filter(|r| r.touching) {
            st.add_particle_force(a.mask[r.i], r.f, r.point);
            if let Some(loads) = st.loads.as_mut().filter(|_| a.mask[r.i] & st.group != 0) {
                let impact = Impact {
                    tri: r.key,
                    f: r.f,
                    x: r.x,
                    v: a.v[r.i],
                    point: r.point,
                    vwall: r.vwall,
                    ptype: a.type_[r.i],
                };
                loads.add(&st.mesh, &impact, sim.state.dt);
            }
        }
        Ok(records)
    }

    /// Particles were reordered: new index k holds old index order[k].
    pub fn permute(&mut self, order: &[usize]) {
        self.history.permute(order);
    }

    pub fn write_restart(&self, sim: &View, out: &mut Encoder) {
        self.history.write(out, sim);
    }

    pub fn read_restart(&mut self, sim: &View, inp: &mut Decoder) -> Result<()> {
        self.history.read(inp, sim)
    }
}

#[cfg(test)]
mod tests {
    use crate::input::script::run_str;
    use crate::math::Vec3;
    use crate::mesh::stl::Mesh;
    use crate::screen::Screen;
    use crate::sim::Simulation;

    const E: f64 = 5e7;
    const NU: f64 = 0.25;
    const R: f64 = 1e-3;

    fn v(x: f64, y: f64, z: f64) -> Vec3 {
        Vec3::new(x, y, z)
    }

    /// Writes `tris` as an STL in the temp dir, named by `tag`.
    fn stl(tag: &str, tris: Vec<[Vec3; 3]>) -> String {
        let p = std::env::temp_dir().join(format!(
            "csh_dem_wall_mesh_{tag}_{}.stl",
            std::process::id()
        ));
        let m = Mesh {
            name: tag.into(),
            triangles: tris,
        };
        m.save(&p, false).unwrap();
        p.to_str().unwrap().to_string()
    }

    /// One sphere of radius R at `x`, at rest, against `wall` (a fix wall/gran tail), run 0.
    fn deck(x: Vec3, fixes: &str) -> String {
        format!(
            "atom_style granular\nunits si\nregion b block -0.02 0.02 -0.02 0.02 -0.02 0.02\n\
             create_box 1 b\ncreate_atoms 1 single {} {} {} units box\nset atom 1 diameter {} density 2500\n\
             fix m1 all property/global youngsModulus peratomtype {E}\n\
             fix m2 all property/global poissonsRatio peratomtype {NU}\n\
             fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5\n\
             fix m4 all property/global coefficientFriction peratomtypepair 1 0.5\n\
             pair_style gran model hertz tangential history\npair_coeff * *\ntimestep 1e-7\n\
             fix i all nve/sphere\n{fixes}\nrun 0\n",
            x.x,
            x.y,
            x.z,
            2.0 * R
        )
    }

    fn err_of(text: &str) -> String {
        match run(text) {
            Ok(_) => panic!("deck ran, an error was expected:\n{text}"),
            Err(e) => e,
        }
    }

    fn run(text: &str) -> Result<Simulation, String> {
        let mut sim = Simulation::new(Screen::new(None, false));
        run_str(&mut sim, "t.in", text)
            .map(|_| sim)
            .map_err(|e| e.to_string())
    }

    const LAW: &str = "model hertz tangential history";

    fn mesh_fixes(file: &str, extra: &str) -> String {
        format!(
            "fix cad all mesh/surface/stress file {file} type 1 {extra}\n\
             fix w all wall/gran {LAW} mesh n_meshes 1 meshes cad"
        )
    }

    /// Hertz against a flat wall of the same material: 4/3 Y* sqrt(R d) d.
    fn hertz(d: f64) -> f64 {
        let ystar = E / (2.0 * (1.0 - NU * NU));
        4.0 / 3.0 * ystar * (R * d).sqrt() * d
    }

    fn square(tag: &str) -> String {
        let a = 0.01;
        stl(
            tag,
            vec![
                [v(-a, -a, 0.), v(a, -a, 0.), v(a, a, 0.)],
                [v(-a, -a, 0.), v(a, a, 0.), v(-a, a, 0.)],
            ],
        )
    }

    /// A sphere on the seam of two coplanar triangles feels one contact, the plane's.
    #[test]
    fn a_sphere_on_a_coplanar_seam_feels_one_plane_contact() {
        let f = square("seam");
        let d = 2e-5;
        for x in [
            v(3e-3, 3e-3, R - d),
            v(3e-3, 2.9e-3, R - d),
            v(-5e-3, 4e-3, R - d),
        ] {
            let sim = run(&deck(x, &mesh_fixes(&f, ""))).unwrap();
            let fz = sim.state.atoms.f[0].z;
            assert!(
                (fz - hertz(d)).abs() < 1e-12 * hertz(d),
                "{x:?}: {fz} vs {}",
                hertz(d)
            );
            // the step's total (f_ID shows it once the step completes)
            let load = sim.state.meshes.get("cad").unwrap().force.z;
            assert!((load + fz).abs() < 1e-12 * fz, "mesh load {load} vs {fz}");
            let plane = run(&deck(
                x,
                &format!("fix w all wall/gran {LAW} primitive type 1 zplane 0.0"),
            ))
            .unwrap();
            assert_eq!(plane.state.atoms.f[0], sim.state.atoms.f[0]);
        }
    }

    /// A sphere under the apex shared by four triangles, or under the ridge of two, touches
    /// the corner or the edge once: Hertz at the distance to that point or line.
    #[test]
    fn apex_and_ridge_contacts_are_counted_once() {
        let (a, h) = (0.008, 0.004);
        let apex = v(0., 0., 0.);
        let c = [v(a, -a, h), v(a, a, h), v(-a, a, h), v(-a, -a, h)];
        let f = stl(
            "pyr",
            (0..4).map(|i| [apex, c[i], c[(i + 1) % 4]]).collect(),
        );
        let d = 3e-5;
        let sim = run(&deck(v(0., 0., -(R - d)), &mesh_fixes(&f, ""))).unwrap();
        let fz = sim.state.atoms.f[0].z;
        assert!(
            (fz + hertz(d)).abs() < 1e-12 * hertz(d),
            "apex {fz} vs {}",
            hertz(d)
        );
        // ridge towards (a, a, h): unit u; the outward normal of the ridge in its vertical plane
        let u = v(a, a, h) / v(a, a, h).norm();
        let n = v(u.x, u.y, -(u.x * u.x + u.y * u.y) / u.z);
        let n = n / n.norm();
        let x = u * 4e-3 + n * (R - d);
        let sim = run(&deck(x, &mesh_fixes(&f, ""))).unwrap();
        let fv = sim.state.atoms.f[0];
        assert!(
            (fv.norm() - hertz(d)).abs() < 1e-9 * hertz(d),
            "ridge {} vs {}",
            fv.norm(),
            hertz(d)
        );
        assert!(
            (fv / fv.norm() - n).norm() < 1e-9,
            "ridge force along the ridge normal"
        );
    }

    /// Around the convex fold of two non-coplanar triangles at a constant distance R - d:
    /// on the arc about the ridge one edge contact (the same Hertz force everywhere), far on a
    /// face one face contact; within sqrt(2 R d) of the ridge on a face, LIGGGHTS 3.8.0 counts
    /// the face and the ridge (active on the higher-id triangle) both, and so does csh-dem (a
    /// LIGGGHTS artifact at convex edges, checked by hand against liggghts; not tested here).
    #[test]
    fn the_force_is_the_same_across_a_folded_edge() {
        // a roof: two faces meeting at the ridge y = 0, z = 0, sloping down at 10 degrees
        let th = 10f64.to_radians();
        let s = th.tan() * 0.01;
        let f = stl(
            "roof",
            vec![
                [v(-0.01, 0., 0.), v(0.01, 0., 0.), v(0.01, 0.01, -s)],
                [v(-0.01, 0., 0.), v(0.01, 0.01, -s), v(-0.01, 0.01, -s)],
                [v(0.01, 0., 0.), v(-0.01, 0., 0.), v(-0.01, -0.01, -s)],
                [v(0.01, 0., 0.), v(-0.01, -0.01, -s), v(0.01, -0.01, -s)],
            ],
        );
        let d = 2e-5;
        let mut centres = Vec::new();
        for k in -7..=7 {
            // on the ridge: the centre on a circle about it
            let phi = th * k as f64 / 8.0;
            centres.push(v(1e-3, (R - d) * phi.sin(), (R - d) * phi.cos()));
        }
        for y0 in [1e-3, 3e-3] {
            for sign in [-1.0, 1.0] {
                let n = v(0., sign * th.sin(), th.cos());
                centres.push(v(1e-3, sign * y0, -y0 * th.tan()) + n * (R - d));
            }
        }
        for x in centres {
            let sim = run(&deck(x, &mesh_fixes(&f, ""))).unwrap();
            let fv = sim.state.atoms.f[0].norm();
            assert!(
                (fv - hertz(d)).abs() < 1e-9 * hertz(d),
                "{x:?}: {fv} vs {}",
                hertz(d)
            );
        }
    }

    /// A sphere pressed onto a conveyor (`surface_vel -4.5 0 0` on the square) is dragged as
    /// by a primitive plane sheared at the same speed (`shear x -4.5`): the same force and
    /// velocity after 20 steps (to 1e-12: the mesh mixes its node velocities barycentrically).
    /// Without surface_vel it is not dragged.
    #[test]
    fn a_conveyor_drags_as_a_sheared_plane() {
        let f = square("belt");
        let x = v(1e-3, 2e-3, R - 2e-5);
        let steps = |fixes: &str| {
            let sim = run(&deck(x, fixes).replace("run 0", "run 20")).unwrap();
            (sim.state.atoms.f[0], sim.state.atoms.v[0])
        };
        let (fm, vm) = steps(&mesh_fixes(&f, "surface_vel -4.5 0. 0."));
        let (fp, vp) = steps(&format!(
            "fix w all wall/gran {LAW} primitive type 1 zplane 0.0 shear x -4.5"
        ));
        assert!(vp.x < -1e-3, "the sheared plane drags: {vp:?}");
        assert!((fm - fp).norm() < 1e-12 * fp.norm(), "{fm:?} vs {fp:?}");
        assert!((vm - vp).norm() < 1e-12 * vp.norm(), "{vm:?} vs {vp:?}");
        let (_, still) = steps(&mesh_fixes(&f, ""));
        assert!(still.x.abs() < 1e-9 * vp.x.abs(), "{still:?}");
    }

    #[test]
    fn bad_mesh_input_is_an_error_with_the_word() {
        let f = square("bad");
        let x = v(0., 0., 2e-3);
        let e = err_of(&deck(
            x,
            &format!("fix w all wall/gran {LAW} mesh n_meshes 1 meshes nosuch"),
        ));
        assert!(
            e.contains("unknown fix mesh/surface") && e.contains("nosuch"),
            "{e}"
        );
        let e = err_of(&deck(
            x,
            "fix cad all mesh/surface file /nonexistent/x.stl type 1",
        ));
        assert!(e.contains("x.stl"), "{e}");
        let e = err_of(&deck(
            x,
            &format!("fix cad all mesh/surface file {f} type 3"),
        ));
        assert!(e.contains("outside 1..1"), "{e}");
        let e = err_of(&deck(
            x,
            &format!("fix cad all mesh/surface file {f} type 1 wobble 2"),
        ));
        assert!(e.contains("scale") && e.contains("wobble"), "{e}");
        let e = err_of(&deck(
            x,
            &format!("fix cad all mesh/surface file {f} type 1 curvature 80"),
        ));
        assert!(e.contains("curvature"), "{e}");
        let e = err_of(&deck(
            x,
            &format!(
                "fix cad all mesh/surface file {f} type 1\nfix mv all move/mesh mesh cad spin 1"
            ),
        ));
        assert!(e.contains("linear/variable") && e.contains("spin"), "{e}");
        let e = err_of(&deck(
            x,
            &format!("fix cad all mesh/surface file {f} type 1 surface_vel v_vx 0 0"),
        ));
        assert!(e.contains("surface_vel") && e.contains("v_vx"), "{e}");
        let e = err_of(&deck(
            x,
            &format!(
                "fix cad all mesh/surface file {f} type 1 surface_vel 1 0 0\n\
                 fix mv all move/mesh mesh cad linear 1 0 0"
            ),
        ));
        assert!(e.contains("surface_vel") && e.contains("cad"), "{e}");
    }

    /// wear finnie needs k_finnie; dump mesh/gran/VTK names what it cannot write.
    #[test]
    fn bad_wear_and_mesh_dump_input_is_an_error() {
        let f = square("wear");
        let x = v(0., 0., 2e-3);
        let e = err_of(&deck(x, &mesh_fixes(&f, "wear finnie")));
        assert!(e.contains("k_finnie") && e.contains("cad"), "{e}");
        let e = err_of(&deck(x, &mesh_fixes(&f, "wear archard")));
        assert!(e.contains("finnie") && e.contains("archard"), "{e}");
        let dump = |d: &str| format!("{}\ndump d all {d}", mesh_fixes(&f, ""));
        for (d, word) in [
            ("mesh/gran/VTK 10 m_*.vtk vel cad", "vel"),
            ("mesh/gran/VTK 10 m.vtk stress cad", "m.vtk"),
            ("mesh/gran/VTK 10 m_*.vtk stress nosuch", "nosuch"),
            ("mesh/gran/VTK 10 m_*.vtk cad", "no value"),
            (
                "mesh/vtk 10 m_*.vtk stress output interpolate",
                "interpolate",
            ),
        ] {
            let e = err_of(&deck(x, &dump(d)));
            assert!(e.contains(word), "{d}: {e}");
        }
        // wear asked of a mesh without it: at the first frame (step 0)
        let e = err_of(&deck(x, &dump("mesh/gran/VTK 10 m_*.vtk wear cad")));
        assert!(e.contains("wear finnie") && e.contains("cad"), "{e}");
    }

    /// mesh/surface keywords: scale, rotate and move in the given order.
    #[test]
    fn scale_rotate_move_place_the_mesh() {
        let f = square("place");
        // the square (half-width 0.01) scaled by 0.5, tilted 90 deg about x (now in the y = 0
        // plane... about x maps z=0 to y=0), moved to y = 2e-3: a wall at y = 2e-3
        let d = 1e-5;
        let x = v(1e-3, 2e-3 - (R - d), 1e-3);
        let sim = run(&deck(
            x,
            &mesh_fixes(&f, "scale 0.5 rotate axis 1 0 0 angle 90 move 0 2e-3 0"),
        ))
        .unwrap();
        let fy = sim.state.atoms.f[0].y;
        assert!(
            (fy + hertz(d)).abs() < 1e-6 * hertz(d),
            "{fy} vs {}",
            hertz(d)
        );
        // outside the scaled square (|x| > 5e-3): no contact
        let sim = run(&deck(
            v(7e-3, 2e-3 - (R - d), 1e-3),
            &mesh_fixes(&f, "scale 0.5 rotate axis 1 0 0 angle 90 move 0 2e-3 0"),
        ))
        .unwrap();
        assert!(sim.state.atoms.f[0].norm() < 1e-6 * hertz(d) + hertz(1e-6));
    }
}
