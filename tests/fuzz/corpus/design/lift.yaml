# Lift-separation sabot petal: bore-rider ring at the front joined to the projectile by thin
# webs, scoop (primary lifting surface) moved rearward near the CG, no cavity.
# Mohanan & Rajesh, "Trajectory predictions of new lift separation sabots", Defence Technology
# 2021 (ring and web: its ref. [6]).
#
# The paper's Tables 1-2 (dimensions) are images missing from its text: every dimension below is
# the reference dimension of MODEL.md section 9, not the paper's, so that results can be compared
# between implementations. 25 mm calibre, L/D 27 long-rod projectile (8 mm diameter).
# Units are in the key names.
name: lift
description: "Lift-separation petal: front ring on webs, scoop at 14 mm (MODEL.md s9 reference)"

geometry:
  projectile_radius_mm: 4.0     # MODEL.md s9 reference: 8 mm dart (L/D 27)
  bore_radius_mm: 12.5          # MODEL.md s9 reference: 25 mm calibre
  petal_length_mm: 45           # MODEL.md s9 reference
  sector_angle_deg: 120         # MODEL.md s9: three petals of 120 deg
  density_kg_m3: 2800           # MODEL.md s9: aluminium alloy
  leading_edge: ring            # lift separation: bore-rider ring ahead of the scoop
  scoop:
    position_mm: 14             # MODEL.md s9 reference xi_ls (near the CG)
    radius_mm: 9.0              # MODEL.md s9 reference r_s
    angle_deg: 35               # MODEL.md s9 reference delta_s
  ring:
    chamfer_angle_deg: 25       # MODEL.md s9: outer chamfer 25 deg
    chamfer_side: outer         # MODEL.md s9
    chamfer_height_mm: 3.5      # full ring height R_b - r_s = 12.5 - 9.0 (MODEL.md s9)
    web_fraction: 0.2           # MODEL.md s9: web mass fraction under the ring

flight:
  mach: 3                       # MODEL.md s9 / paper: Mach 3 launch
  p_inf_Pa: 101325              # MODEL.md s9: sea-level standard atmosphere
  T_inf_K: 288.15               # MODEL.md s9: sea-level standard atmosphere
  gamma: 1.4                    # MODEL.md: air
  R_J_kgK: 287.05               # MODEL.md: air

model:
  windward: shock-train         # MODEL.md s3.3 default
  gap_venting: lateral          # MODEL.md s3.3 default
  pressure_recovery: 1.0        # paper's assumption (MODEL.md s3.1)
  expansion: false              # MODEL.md s3.2 default

run:
  mode: cg                      # paper's first method (MODEL.md s5)
  integrator: cvode             # MODEL.md s6
  until_downrange_m: 6          # covers the paper's figures (Figs. 16, 18)
  separation_clearance_mm: 1.0  # project default (MODEL.md s7)
