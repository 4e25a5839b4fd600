/* Element kernels of the DSD/SST space-time formulation of incompressible Navier-Stokes (seed paper,
   section 2.1, equation 7, with the stabilisation parameters of equations 9-12).

   Pure functions in the spirit of libCEED/Ratel qfunctions: arrays in, arrays out, a context struct for the
   physical parameters, no PETSc objects, no options, no allocation. The assembly (fsi-fluid) calls them
   element by element and scatters the results.

   Space-time element
   ------------------
   Spatial reference element K (P1 tetrahedron: the unit simplex, nodes (0,0,0),(1,0,0),(0,1,0),(0,0,1);
   Q1 hexahedron: [-1,1]^3, nodes in Gmsh/VTK order (-1,-1,-1),(1,-1,-1),(1,1,-1),(-1,1,-1), then the same at
   zeta = +1), times theta in [-1,1] for time. The space-time shape functions are N_a(xi) T_l(theta),
   T_0 = (1-theta)/2 (level t_n^+), T_1 = (1+theta)/2 (level t_{n+1}^-). The mapping is
       x(xi,theta) = sum_a N_a(xi) (T_0 xn_a + T_1 xn1_a),   t = t_n + (1+theta) dt/2,
   so the element deforms linearly in time and the mesh velocity is v = sum_a N_a (xn1_a - xn_a)/dt.
   Space-time derivatives come from this mapping: grad f = F^-T grad_xi f with F = dx/dxi at (xi,theta), and
   the partial time derivative at fixed x is df/dt = (2/dt) df/dtheta - v . grad f. The mesh velocity enters
   nowhere else: there is no ALE convection term to add.

   Quadrature: tetrahedra 4-point (degree 2) rule, hexahedra 2x2x2 Gauss, times 2-point Gauss in theta
   (8 and 16 points). For linear motion this integrates the space-time volume exactly (det F is cubic in
   theta), and int_Q grad N_a dQ exactly (the discrete geometric conservation), see tests/fluid_kernel. It is
   not exact for the cubic convective term or for the rational tau-weighted terms (the usual compromise). Nodes must be
   positively oriented (det F > 0 at every point).

   Unknowns (layout of U, R and the rows/columns of J)
   ---------------------------------------------------
   8 values per spatial node a, node-major (a PETSc block size of 8):
       U[8 a + 4 l + c],  l = 0: t_n^+, l = 1: t_{n+1}^-;  c = 0,1,2: velocity u_x,u_y,u_z;  c = 3: pressure.
   R has the same layout: R[8 a + 4 l + c] is the momentum equation (c < 3) tested with w = N_a T_l e_c, or
   the continuity equation (c = 3) tested with q = N_a T_l. J is row-major, J[i * 8 nen + j] = dR_i/dU_j.

   Residual and signs
   ------------------
   R is the left-hand side of equation 7 over one element, WITHOUT the natural boundary term
   - int_{(P_n)_h} w . h dP (the assembly adds tractions, e.g. outlet Windkessel pressure, on its faces):
       int_Q w . rho (du/dt + u . grad u) + eps(w) : sigma(p,u) + q div u  dQ
     + int_{Omega_n} w_n^+ . rho (u_n^+ - u_n^-) dOmega                               (jump, level-0 rows)
     + int_Q [tau_SUPG (dw/dt + u . grad w) + tau_PSPG grad q / rho] . r_M  dQ         (SUPG/PSPG)
     + int_Q div w  rho tau_LSIC  div u  dQ                                            (LSIC, optional)
   with sigma = -p I + 2 mu eps(u) and the strong momentum residual r_M = rho (du/dt + u . grad u) + grad p.
   The viscous part -div(2 mu eps(u)) of r_M is dropped: it vanishes identically on P1 tetrahedra and is
   neglected on Q1 hexahedra (second derivatives of a trilinear field, the usual practice for linear elements).

   Viscous term of the strong residual (StElementResidualProjected, a departure from the seed's eq. 7)
   ----------------------------------------------------------------------------------------------------
   The *Projected kernels put it back: r_M = rho (du/dt + u . grad u) + grad p - div(2 mu eps(G_h)), with
   G_h a continuous nodal velocity gradient given by the caller (the reconstruction of Jansen, Collis,
   Whiting & Shakib, CMAME 174 (1999) 153: fsi-fluid's option viscous_reconstruction, projection = the
   lumped L2 projection of grad u_h, analytic = a straight pipe's exact gradient, a diagnostic). Not the
   default: on the test pipes the exact term made the Poiseuille solution worse (tetrahedra, 1498 nodes:
   velocity 0.98 -> 2.5%, WSS 6.4 -> 10.4% max, pressure drop 3.0 -> 5.0%; hexahedra, 5945 nodes: 0.32 ->
   1.1%, 0.89 -> 2.8%, 1.4 -> 3.4%) and moved the Womersley tetrahedral WSS by under 1% (fluid/README.md,
   "Wall shear stress").
   The seed prints the jump term without rho; it needs rho to have the units of the other terms (Tezduyar's
   formulation, the seed's reference [16], has it), so rho is included.
   Newton's method then solves J dU = -R. Because the weak form is "inertia + internal stress = boundary
   traction", R at a wall node equals int over the slab of N_a (sigma n) with n the fluid's outward normal,
   i.e. the force of the wall ON the fluid, integrated in time. The force of the fluid on the wall is -R:
   see StElementReactionForce.

   Stabilisation parameters (at every quadrature point; nu = mu/rho)
   ---------------------------------------------------------------
     tau_SUGN12 = (sum over the 2 nen space-time nodes A of |dN_A/dt + u . grad N_A|)^-1
     tau_SUGN3  = h_RGN^2 / (4 nu),  h_RGN = 2 (sum_a |r . grad N_a|)^-1,  r = grad|u_prev| / |grad|u_prev||
     tau_SUPG   = tau_PSPG = (tau_SUGN12^-2 + tau_SUGN3^-2)^-1/2
     tau_LSIC   = tau_SUPG |u|^2 (a viscosity, m^2/s). The seed gives no tau_LSIC; this is our choice, a
                  form used with SUPG/PSPG in Tezduyar's group: it vanishes at rest and is O(|u| h) at high Re.
   The factor 2 in h_RGN follows DESIGN.md (Tezduyar 2003); with it h_RGN is the element length in the
   direction r. Fallback: where r is undefined (|u_prev| = 0, or |grad|u_prev|| h_vol <= 1e-10 |u_prev|,
   e.g. a uniform flow or the first slab from rest), h_RGN = h_vol, the element length from the volume
   V = det F |K| at that point: V^(1/3) for hexahedra (the edge of the cube of volume V) and
   (6 sqrt(2) V)^(1/3) for tetrahedra (the edge of the regular tetrahedron of volume V). With mu = 0,
   tau_SUGN3 = infinity (tau_SUPG = tau_SUGN12).
   The direction r is taken from the previous slab's solution u_prev = u_n^- (interpolated at the point,
   gradient with the point's spatial gradients), not from the current u: our choice; the seed does not
   say at which state its equation 11 is evaluated. Why: r(u) = grad|u|/|grad|u|| is a 0-homogeneous
   function of grad|u| (and of u at u = 0), and sum_a |r . grad N_a| has kinks, so a residual with r(u) is
   not smooth in U: its second derivative grows like 1/|grad|u||^2 near the extrema of |u| (a curved
   vessel's core always has quadrature points close to them; central differences of R along a random
   direction stop converging to J v below a step of ~1e-6 m/s there), and the switch to the fallback
   is a jump of R. The Jacobian was the exact derivative, yet Newton with an exact LU solve lost its
   quadratic convergence on curved meshes: cases/ica/rigid.yaml's first slab went 9.5e-5 -> 4.6e-10
   -> 8.1e-11 -> 3.4e-11 -> 2.5e-11 -> 1.1e-11 (straight pipes keep r fixed by symmetry). With r from
   u_prev, h_RGN and tau_SUGN3 are data of the slab (the element length in the direction in which the
   speed varied at t_n), R is smooth in U up to the kinks of |dN_A/dt + u.grad N_A| in tau_SUGN12, and
   the same slab goes 9.5e-5 -> 7.9e-11 -> 9.2e-16 -> 4.9e-19 (ctest fluid_kernel_curved_newton checks
   this on a small bent vessel). The lag is one slab: O(dt) in the direction of a unit vector that
   enters tau only through tau_SUGN3.

   Return codes: every function returns 0 on success, or one of the ST_ERR_* codes below (nothing is
   written to stderr; the caller turns the code into its own message with StErrorString). */
#ifndef FSI_STKERNEL_H
#define FSI_STKERNEL_H

#define ST_MAX_NODES 8                /* spatial nodes of the largest element (Q1 hexahedron) */
#define ST_MAX_DOF (8 * ST_MAX_NODES) /* unknowns of the largest element */
#define ST_MAX_QPOINTS 16             /* space-time quadrature points of the largest element */

enum {
  ST_SUCCESS      = 0,
  ST_ERR_INVERTED = 1, /* det F <= 0 at a quadrature point (inverted or degenerate element) */
  ST_ERR_ARGUMENT = 2  /* unknown element type, NULL array, rho <= 0, mu < 0 or dt <= 0 */
};

typedef enum { ST_TET4 = 0, ST_HEX8 = 1 } StElementType;

/* Physical and algorithmic parameters, shared by all elements of a slab. SI units. */
typedef struct {
  double rho;                 /* density [kg/m^3], > 0 */
  double mu;                  /* dynamic viscosity [Pa s], >= 0 */
  double dt;                  /* slab length t_{n+1} - t_n [s], > 0 */
  int include_lsic;           /* 1: add the LSIC term */
  int freeze_tau_in_jacobian; /* 1: StElementJacobian omits d(tau)/dU (Newton-like, see there) */
} StContext;

/* What StElementPointData reports at one space-time quadrature point. */
typedef struct {
  double weight;           /* dQ: reference weight * det F * dt/2 [m^3 s] */
  double xi[3], theta;     /* reference coordinates */
  double x[3], t;          /* physical point; t relative to t_n */
  double mesh_velocity[3]; /* v = dx/dt at fixed xi */
  double u[3], p;          /* interpolated velocity and pressure */
  double dudt[3];          /* partial du/dt at fixed x */
  double grad_u[3][3];     /* grad_u[i][j] = du_i/dx_j */
  double grad_p[3];
  double tau_sugn12, tau_sugn3, h_rgn, tau_supg, tau_pspg, tau_lsic;
  int h_rgn_fallback; /* 1 if h_RGN came from the volume fallback (r of u_prev undefined) */
} StPointData;

/* Number of spatial nodes (4 or 8) and of space-time quadrature points (8 or 16) of an element type;
   0 for an unknown type. Not collective; pure. */
int StElementNumNodes(StElementType type);
int StElementNumQuadraturePoints(StElementType type);

/* A short static English text for a return code. */
const char *StErrorString(int code);

/* StElementResidual - the element residual of equation 7 (layout and signs in the header comment).

   Input:  ctx      parameters (rho, mu, dt, include_lsic)
           type     ST_TET4 or ST_HEX8
           xn, xn1  node coordinates at t_n and t_{n+1}, [nen][3]
           U        the element unknowns, 8 nen values (layout above)
           u_prev   u_n^- (the previous slab's solution at t_n) at the nodes, 3 nen values, [3 a + c]
   Output: R        8 nen values, overwritten
   Returns 0, ST_ERR_INVERTED or ST_ERR_ARGUMENT. Not collective; pure; thread safe. */
int StElementResidual(const StContext *ctx, StElementType type, const double xn[][3], const double xn1[][3],
                      const double U[], const double u_prev[], double R[]);

/* StElementResidualLaggedTau - as StElementResidual, but tau_SUPG, tau_PSPG and tau_LSIC (and h_RGN) are
   evaluated from the state U_tau instead of U. With U_tau = U it is StElementResidual. This is the
   residual whose exact derivative at U = U_tau is the frozen-tau Jacobian; it also serves a Picard-like
   iteration with lagged stabilisation. Arguments as StElementResidual, plus U_tau (8 nen values). */
int StElementResidualLaggedTau(const StContext *ctx, StElementType type, const double xn[][3], const double xn1[][3],
                               const double U[], const double U_tau[], const double u_prev[], double R[]);

/* StElementJacobian - the derivative of the element residual with respect to U, row-major (8 nen)^2.

   ctx->freeze_tau_in_jacobian = 0: the exact derivative of StElementResidual, including the derivatives
   of tau_SUGN12 (through u and the sign of each |dN_A/dt + u.grad N_A|) and of tau_LSIC (h_RGN comes from
   u_prev and does not depend on U); away from the kinks of the absolute values it is what central
   differences of R give (tests/fluid_kernel).
   ctx->freeze_tau_in_jacobian = 1: the tau's are held at their values for U (the derivative of
   StElementResidualLaggedTau with respect to U at U = U_tau). Cheaper, and the usual Newton-like choice of
   stabilised codes; Newton then converges linearly rather than quadratically, with a small rate.
   The Jacobian depends on u_prev only through h_RGN (the jump term is linear in U).
   Input as StElementResidual (u_prev is required).
   Output: J, (8 nen)^2 values, overwritten; R, if not NULL, the residual (the same numbers as
   StElementResidual gives), computed in the same pass.
   Cost (gcc -O3, one core of the development machine): hexahedron 62 us with R, tetrahedron 11 us.
   Returns 0, ST_ERR_INVERTED or ST_ERR_ARGUMENT. Not collective; pure; thread safe. */
int StElementJacobian(const StContext *ctx, StElementType type, const double xn[][3], const double xn1[][3],
                      const double U[], const double u_prev[], double R[], double J[]);

/* StElementResidualProjected, StElementJacobianProjected - as StElementResidual and StElementJacobian, but
   the strong momentum residual r_M of the SUPG/PSPG terms includes the viscous part - div(2 mu eps(u)),
   computed from a given continuous velocity gradient (the reconstruction of Jansen, Collis, Whiting &
   Shakib, CMAME 174 (1999) 153; a departure from the seed's equation 7, see "Viscous term of the strong
   residual" above). grad_proj holds, for each node a and level l, the nodal gradient
   grad_proj[18 a + 9 l + 3 i + j] = du_i/dx_j (18 nen values); it is interpolated with the space-time
   shape functions and differentiated once. grad_proj is data: the Jacobian does not differentiate it
   (the caller computes it from U, e.g. by StElementGradientMoments, and the omitted derivative makes
   Newton inexact). Arguments otherwise as StElementResidual / StElementJacobian; grad_proj must not
   be NULL. */
int StElementResidualProjected(const StContext *ctx, StElementType type, const double xn[][3], const double xn1[][3],
                               const double U[], const double u_prev[], const double grad_proj[], double R[]);
int StElementJacobianProjected(const StContext *ctx, StElementType type, const double xn[][3], const double xn1[][3],
                               const double U[], const double u_prev[], const double grad_proj[], double R[],
                               double J[]);

/* StElementGradientMoments - one element's share of the lumped L2 projection of the velocity gradient
   at each level: M[2 a + l] = int N_a dx and P[18 a + 9 l + 3 i + j] = int N_a du_i/dx_j dx over the
   element at t_n (l = 0, velocity of level 0, positions xn) and at t_{n+1} (l = 1, level 1, xn1), with
   the element's spatial quadrature rule (exact for P1). Summed over the elements of a node, P / M is
   the node's projected gradient, the grad_proj of StElementResidualProjected.
   Returns 0, ST_ERR_INVERTED or ST_ERR_ARGUMENT. Not collective; pure. */
int StElementGradientMoments(StElementType type, const double xn[][3], const double xn1[][3], const double U[],
                             double M[], double P[]);

/* StElementReactionForce - the consistent nodal force that the fluid exerts on the element's nodes,
   averaged over the slab: F[3 a + c] = -(R[8 a + c] + R[8 a + 4 + c]) / dt, in newtons.

   Summed over the elements touching a wall node (where velocity is prescribed and the momentum rows are
   replaced by the Dirichlet condition), F is the force of the fluid on the wall at that node, consistent
   with the discrete momentum balance (Galerkin, jump and stabilisation terms included). The two time
   levels are summed because N_a T_0 + N_a T_1 = N_a: the sum is the time integral over the slab of the
   traction weighted by N_a; dividing by dt makes it the slab mean. A node that also lies on a face with a
   prescribed traction h must add its own int N_a h (times -1) in the assembly, since R omits that term.
   Inputs as StElementResidual; F: 3 nen values, overwritten. Returns as StElementResidual. */
int StElementReactionForce(const StContext *ctx, StElementType type, const double xn[][3], const double xn1[][3],
                           const double U[], const double u_prev[], double F[]);

/* StElementPointData - the interpolated fields, the space-time geometry and the stabilisation parameters
   at each of the StElementNumQuadraturePoints(type) points, in the kernel's quadrature order (spatial
   point index fastest, then the time point). For tests, diagnostics and post-processing (e.g. WSS).
   Inputs as StElementResidual (u_prev for h_RGN); data: an array of StElementNumQuadraturePoints(type) entries. */
int StElementPointData(const StContext *ctx, StElementType type, const double xn[][3], const double xn1[][3],
                       const double U[], const double u_prev[], StPointData data[]);

#endif
