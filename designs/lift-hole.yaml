# Lift-separation sabot petal with pressurising holes: the lift petal plus a sinusoidal cavity
# in its inner face that the holes pressurise (paper Fig. 8c, Eq. 23). Mohanan & Rajesh,
# "Trajectory predictions of new lift separation sabots", Defence Technology 2021.
#
# The paper's Tables 1-2 (dimensions) are images missing from its text: every dimension below is
# the project's reference dimension (docs/model.md section 11), not the paper's, so that results
# can be compared between implementations. 25 mm calibre, L/D 27 long-rod projectile (8 mm
# diameter). Units are in the key names.
#
# Why these dimensions (docs/model.md section 11): the paper's Tables 1-2 are missing from its
# text, but the text fixes four static properties, checked with `sabot coeffs` alone:
#   (i)   the primary lifting surface sits near the CG and ahead of it (separation partly by
#         rotation, partly by lift, the paper's Fig. 2b): scoop at 12 mm, CG at 26.9 mm;
#   (ii)  the cavity of the petal with holes lies ahead of the CG (centred at 26.2 mm);
#   (iii) Table 3's order: the conventional petal has the highest C_D, the lowest C_L and the
#         highest C_M (seated: conventional 0.525 / 0.288 / 0.127, lift 0.440 / 0.381 / 0.056,
#         lift-hole 0.440 / 0.674 / 0.060);
#   (iv)  the petal with holes has the least mass and transverse inertia (17.91 / 14.08 /
#         13.62 g; I_yy 2970 / 1932 / 1925 g mm^2).
# With the front bore rider reduced to a thin ring on webs (the paper's ref. [6]) the scoop mouth
# spans r_p to 11 mm; 12 mm is close to the aftmost scoop position that still lets an 8 mm cavity
# lie on the inner face ahead of the CG (about 13 mm). Earlier lift petals (scoop at 14 mm behind
# a 3.5 mm chamfered ring, r_s 9 mm) were nose-down seated (C_M -0.038), had a C_L below the
# conventional's and tumbled on their web foot: they contradicted (i)-(iii).
# Every trajectory result is a prediction, not an input: nothing here is tuned to a trajectory.

name: lift-hole
description: "Lift-separation petal with a pressurised cavity (docs/model.md s11 reference)"

geometry:
  projectile_radius_mm: 4.0     # docs/model.md s11 reference: 8 mm dart (L/D 27)
  bore_radius_mm: 12.5          # docs/model.md s11 reference: 25 mm calibre
  petal_length_mm: 45           # docs/model.md s11 reference
  sector_angle_deg: 120         # docs/model.md s11: three petals of 120 deg
  density_kg_m3: 2800           # docs/model.md s11: aluminium alloy
  leading_edge: ring            # lift separation: bore-rider ring ahead of the scoop
  scoop:
    position_mm: 12             # reference xi_ls: near the CG and ahead of it (docs/model.md)
    radius_mm: 11.0             # reference r_s: the scoop mouth spans r_p to 11 mm
    angle_deg: 35               # docs/model.md s11 reference delta_s
  ring:
    chamfer_angle_deg: 25       # docs/model.md s11: outer chamfer 25 deg
    chamfer_side: outer         # docs/model.md s11
    chamfer_height_mm: 1.5      # full ring height R_b - r_s = 12.5 - 11.0
    web_fraction: 0.2           # docs/model.md s11: web mass fraction under the ring
  cavity:
    start_mm: 22.2              # reference xi_c: the cavity lies ahead of the CG
    length_mm: 8                # reference l
    amplitude_mm: 3             # docs/model.md s11 reference h
    pressurised: true           # docs/model.md s11: holes (paper Fig. 8c)

launch:
  # Launch loads at peak base pressure (docs/model.md s14). Stated assumptions, not measured
  # data for this round: they rank designs and set a consistent floor, they do not certify one.
  base_pressure_MPa: 350        # peak base pressure of the 350 MPa class of high-velocity guns
  dart_mass_kg: auto            # the discard's default dart: tungsten L/D 27 on r_p (0.191 kg)
  yield_strength_MPa: 503       # 7075-T6 aluminium (the 2800 kg/m^3 alloy), 0.2% proof stress
  safety_factor: 1.0            # assumption: margins against yield itself at the peak pressure
  groove_start_mm: auto         # grooves over the inner face on the dart: from the scoop's foot
  groove_end_mm: auto           # ... to the heel, less the cavity (no groove contact under it)
  engagement_factor: 0.5        # assumption: half the inner face's arc carries tooth shear
  load_introduction_mm: auto    # one local wall thickness at the rear face (not checked there)
  petals: 0                     # 0: 360 deg / sector angle = 3 petals

flight:
  mach: 3                       # docs/model.md s11 / paper: Mach 3 launch
  p_inf_Pa: 101325              # docs/model.md s11: sea-level standard atmosphere
  T_inf_K: 288.15               # docs/model.md s11: sea-level standard atmosphere
  gamma: 1.4                    # docs/model.md: air
  R_J_kgK: 287.05               # docs/model.md: air

model:
  windward: shock-train         # docs/model.md s6 default
  gap_venting: lateral          # docs/model.md s6 default
  pressure_recovery: 1.0        # paper's assumption (docs/model.md s5)
  expansion: false              # docs/model.md s5 default
  gap_threshold_mm: auto        # viscous limit h_v: boundary layer at the heel (docs/model.md s6)

run:
  mode: cg                      # paper's first method (docs/model.md s2)
  integrator: cvode             # docs/model.md s8
  until_downrange_m: 6          # covers the paper's figures (Figs. 16, 18)
  separation_clearance_mm: 1.0  # project default (docs/model.md s9)
