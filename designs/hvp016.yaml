# HVP_016: the paper's validation sabot (Mohanan & Rajesh, Defence Technology 2021), flown at
# Mach 7.5 and p_inf = 0.67 bar.
#
# Its Table 1 (dimensions) is an image missing from the paper's text, so this is NOT the real
# HVP_016 geometry: it is the conventional-type reference geometry of docs/model.md section 11 scaled
# by 1.2 to a 30 mm bore (every length x1.2: r_p 4.0 -> 4.8, R_b 12.5 -> 15.0, L 45 -> 54,
# r_s 9.0 -> 10.8 mm; angles, sector and material unchanged). Units are in the key names.
name: hvp016
description: "HVP_016 validation case: conventional reference geometry x1.2 (30 mm bore), Mach 7.5"

geometry:
  projectile_radius_mm: 4.8     # docs/model.md s11 reference 4.0 mm x1.2 (assumed, Table 1 missing)
  bore_radius_mm: 15.0          # docs/model.md s11 reference 12.5 mm x1.2: 30 mm bore (assumed)
  petal_length_mm: 54           # docs/model.md s11 reference 45 mm x1.2 (assumed)
  sector_angle_deg: 120         # docs/model.md s11: three petals of 120 deg
  density_kg_m3: 2800           # docs/model.md s11: aluminium alloy (assumed)
  leading_edge: blunt           # conventional type (docs/model.md s11: "conventional-type geometry")
  scoop:
    position_mm: 0              # conventional: scoop at the leading edge
    radius_mm: 10.8             # docs/model.md s11 reference 9.0 mm x1.2 (assumed)
    angle_deg: 35               # docs/model.md s11 reference delta_s, unscaled

launch:
  # Launch loads at peak base pressure (docs/model.md s14). Stated assumptions, not measured
  # data for this round: they rank designs and set a consistent floor, they do not certify one.
  base_pressure_MPa: 350        # peak base pressure of the 350 MPa class of high-velocity guns
  dart_mass_kg: auto            # the discard's default dart: tungsten L/D 27 on r_p (0.330 kg for r_p 4.8 mm)
  yield_strength_MPa: 503       # 7075-T6 aluminium (the 2800 kg/m^3 alloy), 0.2% proof stress
  safety_factor: 1.0            # assumption: margins against yield itself at the peak pressure
  groove_start_mm: auto         # grooves over the inner face on the dart: from the scoop's foot
  groove_end_mm: auto           # ... to the heel, less the cavity (no groove contact under it)
  engagement_factor: 0.5        # assumption: half the inner face's arc carries tooth shear
  load_introduction_mm: auto    # one local wall thickness at the rear face (not checked there)
  petals: 0                     # 0: 360 deg / sector angle = 3 petals

flight:
  mach: 7.5                     # paper: HVP_016 test condition
  p_inf_Pa: 67000               # paper: 0.67 bar
  T_inf_K: 288.15               # not given by the paper: assumed sea-level standard temperature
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
  until_downrange_m: 6          # same window as the Mach 3 designs
  separation_clearance_mm: 1.0  # project default (docs/model.md s9)
