# Conventional sabot petal: blunt leading-edge face, scoop (primary lifting surface) at the
# leading edge, no cavity. Mohanan & Rajesh, "Trajectory predictions of new lift separation
# sabots", Defence Technology 2021.
#
# The paper's Tables 1-2 (dimensions) are images missing from its text: every dimension below is
# the reference dimension of MODEL.md section 9, not the paper's, so that results can be compared
# between implementations. 25 mm calibre, L/D 27 long-rod projectile (8 mm diameter).
# Units are in the key names.
name: conventional
description: "Conventional petal: blunt leading edge, scoop at the front (MODEL.md s9 reference)"

geometry:
  projectile_radius_mm: 4.0     # MODEL.md s9 reference: 8 mm dart (L/D 27)
  bore_radius_mm: 12.5          # MODEL.md s9 reference: 25 mm calibre
  petal_length_mm: 45           # MODEL.md s9 reference
  sector_angle_deg: 120         # MODEL.md s9: three petals of 120 deg
  density_kg_m3: 2800           # MODEL.md s9: aluminium alloy
  leading_edge: blunt           # conventional: blunt face from r_s to R_b (MODEL.md s2)
  scoop:
    position_mm: 0              # MODEL.md s9: conventional scoop at the leading edge
    radius_mm: 9.0              # MODEL.md s9 reference r_s
    angle_deg: 35               # MODEL.md s9 reference delta_s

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
  until_downrange_m: 6          # covers the paper's figures (~2.3 m of interaction, Fig. 18a)
  separation_clearance_mm: 1.0  # project default (MODEL.md s7)
