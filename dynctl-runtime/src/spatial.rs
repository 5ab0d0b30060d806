//! Small spatial-algebra types generic over [`Real`]: 3-vectors, 3×3 matrices, rigid poses,
//! spatial motion and force vectors and rigid-body inertias (Featherstone, *Rigid Body Dynamics
//! Algorithms*, ch. 2).
//!
//! Spatial vectors are stored as `(angular, linear)` pairs, as in Featherstone's book; the
//! public API converts to the `[linear; angular]` row order of the Jacobian convention.

use crate::Real;
use core::ops::{Add, AddAssign, Mul, Neg, Sub};

/// A 3-vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vec3<T>(pub [T; 3]);

impl<T: Real> Vec3<T> {
    /// The zero vector.
    #[inline(always)]
    pub fn zero() -> Self {
        Vec3([T::zero(); 3])
    }
    /// Converts a constant vector.
    #[inline(always)]
    pub fn from_f64(v: [f64; 3]) -> Self {
        Vec3([T::from_f64(v[0]), T::from_f64(v[1]), T::from_f64(v[2])])
    }
    /// Cross product `self × b`.
    #[inline(always)]
    pub fn cross(self, b: Self) -> Self {
        let a = self.0;
        let b = b.0;
        Vec3([
            a[1].mul_sub(b[2], a[2] * b[1]),
            a[2].mul_sub(b[0], a[0] * b[2]),
            a[0].mul_sub(b[1], a[1] * b[0]),
        ])
    }
    /// Dot product.
    #[inline(always)]
    pub fn dot(self, b: Self) -> T {
        self.0[2].mul_add(b.0[2], self.0[1].mul_add(b.0[1], self.0[0] * b.0[0]))
    }
    /// Multiplies by a scalar.
    #[inline(always)]
    pub fn scale(self, s: T) -> Self {
        Vec3([self.0[0] * s, self.0[1] * s, self.0[2] * s])
    }
}

impl<T: Real> Add for Vec3<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, b: Self) -> Self {
        Vec3([self.0[0] + b.0[0], self.0[1] + b.0[1], self.0[2] + b.0[2]])
    }
}
impl<T: Real> AddAssign for Vec3<T> {
    #[inline(always)]
    fn add_assign(&mut self, b: Self) {
        *self = *self + b;
    }
}
impl<T: Real> Sub for Vec3<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, b: Self) -> Self {
        Vec3([self.0[0] - b.0[0], self.0[1] - b.0[1], self.0[2] - b.0[2]])
    }
}
impl<T: Real> Neg for Vec3<T> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Vec3([-self.0[0], -self.0[1], -self.0[2]])
    }
}

/// A 3×3 matrix, row-major: `self.0[row][col]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mat3<T>(pub [[T; 3]; 3]);

impl<T: Real> Mat3<T> {
    /// The identity.
    #[inline(always)]
    pub fn identity() -> Self {
        let (o, z) = (T::one(), T::zero());
        Mat3([[o, z, z], [z, o, z], [z, z, o]])
    }
    /// Converts a constant matrix.
    #[inline(always)]
    pub fn from_f64(m: [[f64; 3]; 3]) -> Self {
        Mat3(m.map(|r| r.map(T::from_f64)))
    }
    /// The transpose.
    #[inline(always)]
    pub fn transpose(self) -> Self {
        let m = self.0;
        Mat3([
            [m[0][0], m[1][0], m[2][0]],
            [m[0][1], m[1][1], m[2][1]],
            [m[0][2], m[1][2], m[2][2]],
        ])
    }
    /// `selfᵀ v`.
    #[inline(always)]
    pub fn tr_mul(self, v: Vec3<T>) -> Vec3<T> {
        let m = self.0;
        let v = v.0;
        Vec3([
            m[2][0].mul_add(v[2], m[1][0].mul_add(v[1], m[0][0] * v[0])),
            m[2][1].mul_add(v[2], m[1][1].mul_add(v[1], m[0][1] * v[0])),
            m[2][2].mul_add(v[2], m[1][2].mul_add(v[1], m[0][2] * v[0])),
        ])
    }
    /// Column `j`.
    #[inline(always)]
    pub fn col(self, j: usize) -> Vec3<T> {
        Vec3([self.0[0][j], self.0[1][j], self.0[2][j]])
    }
}

impl<T: Real> Mul<Vec3<T>> for Mat3<T> {
    type Output = Vec3<T>;
    #[inline(always)]
    fn mul(self, v: Vec3<T>) -> Vec3<T> {
        let m = self.0;
        let v = v.0;
        Vec3([
            m[0][2].mul_add(v[2], m[0][1].mul_add(v[1], m[0][0] * v[0])),
            m[1][2].mul_add(v[2], m[1][1].mul_add(v[1], m[1][0] * v[0])),
            m[2][2].mul_add(v[2], m[2][1].mul_add(v[1], m[2][0] * v[0])),
        ])
    }
}

impl<T: Real> Mul for Mat3<T> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, b: Self) -> Self {
        let a = self.0;
        let b = b.0;
        let e = |i: usize, j: usize| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        Mat3([
            [e(0, 0), e(0, 1), e(0, 2)],
            [e(1, 0), e(1, 1), e(1, 2)],
            [e(2, 0), e(2, 1), e(2, 2)],
        ])
    }
}

/// A symmetric 3×3 matrix stored as `[xx, yy, zz, xy, xz, yz]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sym3<T>(pub [T; 6]);

impl<T: Real> Sym3<T> {
    /// The zero matrix.
    #[inline(always)]
    pub fn zero() -> Self {
        Sym3([T::zero(); 6])
    }
    /// Converts a constant matrix.
    #[inline(always)]
    pub fn from_f64(s: [f64; 6]) -> Self {
        Sym3(s.map(T::from_f64))
    }
    /// Expands to a full matrix.
    #[inline(always)]
    pub fn to_mat3(self) -> Mat3<T> {
        let [xx, yy, zz, xy, xz, yz] = self.0;
        Mat3([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    }
    /// Keeps the symmetric part of a full matrix known to be symmetric (upper triangle).
    #[inline(always)]
    pub fn from_mat3_upper(m: Mat3<T>) -> Self {
        let m = m.0;
        Sym3([m[0][0], m[1][1], m[2][2], m[0][1], m[0][2], m[1][2]])
    }
    /// `self · v`.
    #[inline(always)]
    pub fn mul_vec(self, v: Vec3<T>) -> Vec3<T> {
        let [xx, yy, zz, xy, xz, yz] = self.0;
        let [x, y, z] = v.0;
        Vec3([
            xz.mul_add(z, xy.mul_add(y, xx * x)),
            yz.mul_add(z, yy.mul_add(y, xy * x)),
            zz.mul_add(z, yz.mul_add(y, xz * x)),
        ])
    }
    /// Multiplies by a scalar.
    #[inline(always)]
    pub fn scale(self, s: T) -> Self {
        Sym3(self.0.map(|x| x * s))
    }
    /// `R · self · Rᵀ`.
    #[inline(always)]
    pub fn rotate(self, r: Mat3<T>) -> Self {
        let a = self.to_mat3();
        Sym3::from_mat3_upper(r * (a * r.transpose()))
    }
}

impl<T: Real> Add for Sym3<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, b: Self) -> Self {
        let mut o = self.0;
        for (x, y) in o.iter_mut().zip(b.0) {
            *x += y;
        }
        Sym3(o)
    }
}

/// `a× b×` as a matrix (`[a]×[b]×`), used by the inertia shift; `(a× b×)ᵢⱼ = bᵢaⱼ − (a·b)δᵢⱼ`.
#[inline(always)]
fn cross_cross<T: Real>(a: Vec3<T>, b: Vec3<T>) -> Mat3<T> {
    let d = a.dot(b);
    let (a, b) = (a.0, b.0);
    let mut m = [[T::zero(); 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, e) in row.iter_mut().enumerate() {
            *e = b[i] * a[j];
            if i == j {
                *e -= d;
            }
        }
    }
    Mat3(m)
}

/// A spatial motion vector (velocity or acceleration): angular part, then linear part, both in
/// the coordinates of one frame, the linear part being the velocity of the point at its origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion<T> {
    /// Angular velocity ω.
    pub ang: Vec3<T>,
    /// Linear velocity of the frame origin.
    pub lin: Vec3<T>,
}

/// A spatial force vector: moment about the frame origin, then force.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Force<T> {
    /// Moment n about the frame origin.
    pub ang: Vec3<T>,
    /// Force f.
    pub lin: Vec3<T>,
}

impl<T: Real> Motion<T> {
    /// The zero motion.
    #[inline(always)]
    pub fn zero() -> Self {
        Motion {
            ang: Vec3::zero(),
            lin: Vec3::zero(),
        }
    }
    /// Spatial cross product for motions: `self × m`.
    #[inline(always)]
    pub fn cross_motion(self, m: Self) -> Self {
        Motion {
            ang: self.ang.cross(m.ang),
            lin: self.ang.cross(m.lin) + self.lin.cross(m.ang),
        }
    }
    /// Spatial cross product for forces: `self ×* f`.
    #[inline(always)]
    pub fn cross_force(self, f: Force<T>) -> Force<T> {
        Force {
            ang: self.ang.cross(f.ang) + self.lin.cross(f.lin),
            lin: self.ang.cross(f.lin),
        }
    }
    /// The pairing `selfᵀ f` (power).
    #[inline(always)]
    pub fn dot(self, f: Force<T>) -> T {
        self.ang.dot(f.ang) + self.lin.dot(f.lin)
    }
    /// Multiplies by a scalar.
    #[inline(always)]
    pub fn scale(self, s: T) -> Self {
        Motion {
            ang: self.ang.scale(s),
            lin: self.lin.scale(s),
        }
    }
}

impl<T: Real> Add for Motion<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, m: Self) -> Self {
        Motion {
            ang: self.ang + m.ang,
            lin: self.lin + m.lin,
        }
    }
}

impl<T: Real> Force<T> {
    /// The zero force.
    #[inline(always)]
    pub fn zero() -> Self {
        Force {
            ang: Vec3::zero(),
            lin: Vec3::zero(),
        }
    }
    /// Multiplies by a scalar.
    #[inline(always)]
    pub fn scale(self, s: T) -> Self {
        Force {
            ang: self.ang.scale(s),
            lin: self.lin.scale(s),
        }
    }
}
impl<T: Real> Add for Force<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, f: Self) -> Self {
        Force {
            ang: self.ang + f.ang,
            lin: self.lin + f.lin,
        }
    }
}
impl<T: Real> AddAssign for Force<T> {
    #[inline(always)]
    fn add_assign(&mut self, f: Self) {
        *self = *self + f;
    }
}
impl<T: Real> Sub for Force<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, f: Self) -> Self {
        Force {
            ang: self.ang - f.ang,
            lin: self.lin - f.lin,
        }
    }
}

/// The spatial inertia of a rigid body about the origin of the frame it is expressed in:
/// mass `m`, first moment `h = m c` (c the centre of mass) and rotational inertia about the
/// origin `Ī = I_c − m [c]×[c]×`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia<T> {
    /// Mass m.
    pub mass: T,
    /// First moment of mass h = m c.
    pub h: Vec3<T>,
    /// Rotational inertia about the frame origin.
    pub ibar: Sym3<T>,
}

impl<T: Real> Inertia<T> {
    /// The inertia of nothing.
    #[inline(always)]
    pub fn zero() -> Self {
        Inertia {
            mass: T::zero(),
            h: Vec3::zero(),
            ibar: Sym3::zero(),
        }
    }
    /// From mass, centre of mass and rotational inertia about the centre of mass.
    #[inline(always)]
    pub fn from_com(mass: T, com: Vec3<T>, i_com: Sym3<T>) -> Self {
        let h = com.scale(mass);
        // Ī = I_c − m c× c×
        let cc = cross_cross(com, h);
        let shift = Sym3([
            -cc.0[0][0],
            -cc.0[1][1],
            -cc.0[2][2],
            -cc.0[0][1],
            -cc.0[0][2],
            -cc.0[1][2],
        ]);
        Inertia {
            mass,
            h,
            ibar: i_com + shift,
        }
    }
    /// Converts constants.
    #[inline(always)]
    pub fn from_f64(i: &Inertia<f64>) -> Self {
        Inertia {
            mass: T::from_f64(i.mass),
            h: Vec3::from_f64(i.h.0),
            ibar: Sym3::from_f64(i.ibar.0),
        }
    }
    /// From the ten dynamic parameters in Pinocchio's layout
    /// `[m, m c_x, m c_y, m c_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]`, the rotational inertia
    /// about the frame origin (`p` has at least 10 entries; the first 10 are read).
    #[inline(always)]
    pub fn from_parameters(p: &[T]) -> Self {
        Inertia {
            mass: p[0],
            h: Vec3([p[1], p[2], p[3]]),
            // Sym3 is [xx, yy, zz, xy, xz, yz]
            ibar: Sym3([p[4], p[6], p[9], p[5], p[7], p[8]]),
        }
    }
    /// The ten dynamic parameters in Pinocchio's layout (see
    /// [`from_parameters`](Self::from_parameters)).
    #[inline(always)]
    pub fn to_parameters(&self) -> [T; 10] {
        let [xx, yy, zz, xy, xz, yz] = self.ibar.0;
        let [hx, hy, hz] = self.h.0;
        [self.mass, hx, hy, hz, xx, xy, yy, xz, yz, zz]
    }
    /// The inertia whose parameter `k` (Pinocchio's layout) is 1 and the others 0: the
    /// regressor's column basis.
    #[inline(always)]
    pub fn unit_parameter(k: usize) -> Self {
        let mut p = [T::zero(); 10];
        p[k] = T::one();
        Self::from_parameters(&p)
    }
    /// Centre of mass `h / m` (undefined for a massless body).
    pub fn com(&self) -> Vec3<T> {
        self.h.scale(T::one() / self.mass)
    }
    /// `I v`: the momentum of a body moving with velocity `v`.
    #[inline(always)]
    pub fn mul_motion(&self, v: Motion<T>) -> Force<T> {
        // n = Ī ω + h × v ;  f = m v − h × ω
        Force {
            ang: self.ibar.mul_vec(v.ang) + self.h.cross(v.lin),
            lin: v.lin.scale(self.mass) - self.h.cross(v.ang),
        }
    }
    /// The rate `İ = v ×* I − I (v ×)` of an inertia `I` that is constant in a frame moving
    /// with velocity `v = (ω, v_o)` (both in that frame): the time derivative of the body's
    /// inertia in a fixed frame, pulled back to the moving frame.
    ///
    /// `İ` is symmetric and has the structure of an inertia with mass 0 (every `Inertia`
    /// operation is linear in `(m, h, Ī)`), with `h' = ω × h + m v_o` and
    /// `Ī' = ω×Ī − Īω× − (v_o× h× + h× v_o×) = N + Nᵀ`, `N = ω×Ī − h v_oᵀ + (h·v_o) 1`.
    #[inline(always)]
    pub fn rate(&self, v: Motion<T>) -> Inertia<T> {
        let (w, vo, h) = (v.ang, v.lin, self.h);
        let ibar = self.ibar.to_mat3();
        // N = ω×Ī − h v_oᵀ + (h·v_o) 1, column by column (ω × Īⱼ), the diagonal's h·v_o
        // entering as the two terms it does not cancel
        let cols = [0, 1, 2].map(|j| w.cross(ibar.col(j)));
        let hv = |r: usize, c: usize| h.0[r] * vo.0[c];
        let n = |r: usize, c: usize| {
            if r == c {
                let (a, b) = ((r + 1) % 3, (r + 2) % 3);
                cols[c].0[r] + hv(a, a) + hv(b, b)
            } else {
                cols[c].0[r] - hv(r, c)
            }
        };
        // Ī' = N + Nᵀ (upper triangle)
        let sym = |r: usize, c: usize| n(r, c) + n(c, r);
        Inertia {
            mass: T::zero(),
            h: w.cross(h) + vo.scale(self.mass),
            ibar: Sym3([
                sym(0, 0),
                sym(1, 1),
                sym(2, 2),
                sym(0, 1),
                sym(0, 2),
                sym(1, 2),
            ]),
        }
    }
}

impl<T: Real> Add for Inertia<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, b: Self) -> Self {
        Inertia {
            mass: self.mass + b.mass,
            h: self.h + b.h,
            ibar: self.ibar + b.ibar,
        }
    }
}
impl<T: Real> AddAssign for Inertia<T> {
    #[inline(always)]
    fn add_assign(&mut self, b: Self) {
        *self = *self + b;
    }
}

/// The placement of a child frame in a parent frame (Pinocchio's `SE3`): `rot` has the child's
/// axes as columns in parent coordinates and `trans` is the child origin in parent coordinates,
/// so a point maps as `p_parent = rot · p_child + trans`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose<T> {
    /// Rotation from child to parent coordinates.
    pub rot: Mat3<T>,
    /// Child origin in parent coordinates.
    pub trans: Vec3<T>,
}

impl<T: Real> Pose<T> {
    /// The identity placement.
    #[inline(always)]
    pub fn identity() -> Self {
        Pose {
            rot: Mat3::identity(),
            trans: Vec3::zero(),
        }
    }
    /// Converts constants.
    #[inline(always)]
    pub fn from_f64(p: &Pose<f64>) -> Self {
        Pose {
            rot: Mat3::from_f64(p.rot.0),
            trans: Vec3::from_f64(p.trans.0),
        }
    }
    /// `self ∘ child`: the placement of `child`'s frame in `self`'s parent.
    #[inline(always)]
    pub fn compose(&self, child: &Self) -> Self {
        Pose {
            rot: self.rot * child.rot,
            trans: self.trans + self.rot * child.trans,
        }
    }
    /// The inverse placement.
    #[inline(always)]
    pub fn inverse(&self) -> Self {
        let rt = self.rot.transpose();
        Pose {
            rot: rt,
            trans: -(rt * self.trans),
        }
    }
    /// Maps a point from child to parent coordinates.
    #[inline(always)]
    pub fn act_point(&self, p: Vec3<T>) -> Vec3<T> {
        self.rot * p + self.trans
    }
    /// Motion from child to parent coordinates: `ω = R ω'`, `v = R v' + p × ω`.
    #[inline(always)]
    pub fn act_motion(&self, m: Motion<T>) -> Motion<T> {
        let ang = self.rot * m.ang;
        Motion {
            ang,
            lin: self.rot * m.lin + self.trans.cross(ang),
        }
    }
    /// Motion from parent to child coordinates: `ω' = Rᵀ ω`, `v' = Rᵀ (v − p × ω)`.
    #[inline(always)]
    pub fn inv_act_motion(&self, m: Motion<T>) -> Motion<T> {
        Motion {
            ang: self.rot.tr_mul(m.ang),
            lin: self.rot.tr_mul(m.lin - self.trans.cross(m.ang)),
        }
    }
    /// Force from child to parent coordinates: `f = R f'`, `n = R n' + p × f`.
    #[inline(always)]
    pub fn act_force(&self, f: Force<T>) -> Force<T> {
        let lin = self.rot * f.lin;
        Force {
            ang: self.rot * f.ang + self.trans.cross(lin),
            lin,
        }
    }
    /// Inertia from child to parent coordinates:
    /// `h = R h' + m p`, `Ī = R Ī' Rᵀ − p× (R h')× − (R h' + m p)× p×`.
    #[inline(always)]
    pub fn act_inertia(&self, i: &Inertia<T>) -> Inertia<T> {
        let p = self.trans;
        let hr = self.rot * i.h;
        let h = hr + p.scale(i.mass);
        let rot = i.ibar.rotate(self.rot);
        let a = cross_cross(p, hr);
        let b = cross_cross(h, p);
        let mut ibar = rot.0;
        let idx = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];
        for (k, (r, c)) in idx.into_iter().enumerate() {
            ibar[k] = ibar[k] - a.0[r][c] - b.0[r][c];
        }
        Inertia {
            mass: i.mass,
            h,
            ibar: Sym3(ibar),
        }
    }
}

/// A general 6×6 matrix mapping motions to forces (articulated inertias, Coriolis operators),
/// in `(angular, linear)` order: `self.0[row][col]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mat6<T>(pub [[T; 6]; 6]);

impl<T: Real> Mat6<T> {
    /// The zero matrix.
    #[inline(always)]
    pub fn zero() -> Self {
        Mat6([[T::zero(); 6]; 6])
    }
    /// The matrix of a rigid-body inertia.
    #[inline(always)]
    pub fn from_inertia(i: &Inertia<T>) -> Self {
        Self::from_columns(|m| i.mul_motion(m))
    }
    /// The matrix of a linear map, from its action on the unit motions.
    #[inline(always)]
    pub fn from_columns(map: impl Fn(Motion<T>) -> Force<T>) -> Self {
        let mut out = Self::zero();
        for k in 0..6 {
            let f = map(Motion::unit(k)).to_array();
            for (r, row) in out.0.iter_mut().enumerate() {
                row[k] = f[r];
            }
        }
        out
    }
    /// `self · m`.
    #[inline(always)]
    pub fn mul_motion(&self, m: Motion<T>) -> Force<T> {
        let v = m.to_array();
        let mut f = [T::zero(); 6];
        for (r, row) in self.0.iter().enumerate() {
            let mut acc = row[0] * v[0];
            for k in 1..6 {
                acc += row[k] * v[k];
            }
            f[r] = acc;
        }
        Force::from_array(f)
    }
}

impl<T: Real> Add for Mat6<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, b: Self) -> Self {
        let mut o = self.0;
        for (ro, rb) in o.iter_mut().zip(b.0) {
            for (x, y) in ro.iter_mut().zip(rb) {
                *x += y;
            }
        }
        Mat6(o)
    }
}
impl<T: Real> AddAssign for Mat6<T> {
    #[inline(always)]
    fn add_assign(&mut self, b: Self) {
        *self = *self + b;
    }
}

impl<T: Real> Motion<T> {
    /// The `k`-th unit motion in `(angular, linear)` order.
    #[inline(always)]
    pub fn unit(k: usize) -> Self {
        let mut a = [T::zero(); 6];
        a[k] = T::one();
        Self::from_array(a)
    }
    /// From `[ω; v]`.
    #[inline(always)]
    pub fn from_array(a: [T; 6]) -> Self {
        Motion {
            ang: Vec3([a[0], a[1], a[2]]),
            lin: Vec3([a[3], a[4], a[5]]),
        }
    }
    /// As `[ω; v]`.
    #[inline(always)]
    pub fn to_array(self) -> [T; 6] {
        let (a, l) = (self.ang.0, self.lin.0);
        [a[0], a[1], a[2], l[0], l[1], l[2]]
    }
}

impl<T: Real> Force<T> {
    /// From `[n; f]`.
    #[inline(always)]
    pub fn from_array(a: [T; 6]) -> Self {
        Force {
            ang: Vec3([a[0], a[1], a[2]]),
            lin: Vec3([a[3], a[4], a[5]]),
        }
    }
    /// As `[n; f]`.
    #[inline(always)]
    pub fn to_array(self) -> [T; 6] {
        let (a, l) = (self.ang.0, self.lin.0);
        [a[0], a[1], a[2], l[0], l[1], l[2]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use dynctl_test_rng::Rng;

    fn vec3(rng: &mut Rng) -> Vec3<f64> {
        Vec3([0; 3].map(|_| rng.uniform(-1.0, 1.0)))
    }

    fn motion(rng: &mut Rng) -> Motion<f64> {
        Motion {
            ang: vec3(rng),
            lin: vec3(rng),
        }
    }

    fn norm(f: Force<f64>) -> f64 {
        f.to_array().iter().map(|x| x * x).sum::<f64>().sqrt()
    }

    #[test]
    fn inertia_rate_is_v_cross_star_i_minus_i_v_cross() {
        let mut rng = Rng::new(7);
        for _ in 0..100 {
            // Linear in (m, h, Ī): any values will do, physical or not.
            let inertia = Inertia {
                mass: rng.uniform(0.0, 2.0),
                h: vec3(&mut rng),
                ibar: Sym3([0; 6].map(|_| rng.uniform(-1.0, 1.0))),
            };
            let (v, x) = (motion(&mut rng), motion(&mut rng));
            // İ x = v ×* (I x) − I (v × x)
            let expect =
                v.cross_force(inertia.mul_motion(x)) - inertia.mul_motion(v.cross_motion(x));
            let err = norm(inertia.rate(v).mul_motion(x) - expect);
            assert!(err < 1e-14 * (1.0 + norm(expect)), "İ x off by {err}");
        }
    }
}
