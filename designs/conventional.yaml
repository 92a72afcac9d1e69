# Conventional sabot petal: blunt leading-edge face, scoop (primary lifting surface) at the
# leading edge, no cavity. Mohanan & Rajesh, "Trajectory predictions of new lift separation
# sabots", Defence Technology 2021.
#
# The paper's Tables 1-2 (dimensions) are images missing from its text: every dimension below is
# the reference dimension of docs/model.md section 11, not the paper's, so that results can be compared
# between implementations. 25 mm calibre, L/D 27 long-rod projectile (8 mm diameter).
# Units are in the key names.
name: conventional
description: "Conventional petal: blunt leading edge, scoop at the front (docs/model.md s11 reference)"

geometry:
  projectile_radius_mm: 4.0     # docs/model.md s11 reference: 8 mm dart (L/D 27)
  bore_radius_mm: 12.5          # docs/model.md s11 reference: 25 mm calibre
  petal_length_mm: 45           # docs/model.md s11 reference
  sector_angle_deg: 120         # docs/model.md s11: three petals of 120 deg
  density_kg_m3: 2800           # docs/model.md s11: aluminium alloy
  leading_edge: blunt           # conventional: blunt face from r_s to R_b (docs/model.md s3)
  scoop:
    position_mm: 0              # docs/model.md s11: conventional scoop at the leading edge
    radius_mm: 9.0              # docs/model.md s11 reference r_s
    angle_deg: 35               # docs/model.md s11 reference delta_s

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
  until_downrange_m: 6          # covers the paper's figures (~2.3 m of interaction, Fig. 18a)
  separation_clearance_mm: 1.0  # project default (docs/model.md s9)
