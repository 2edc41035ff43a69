# Bearing catalog: the geometry the model and the diagnosis use.
#
# Compiled into the library (src/bearing/catalog.rs includes this file), so the
# binaries need no file at run time; a user can also pass a catalog file of the same form.
#
# Units are in the key names: millimetres for sizes, micrometres for the clearance,
# degrees for the contact angle, GPa for Young's modulus, kg/m^3 for density.
#
# - conformity_inner / conformity_outer: groove radius / ball diameter (f = r / d).
#   Catalogs rarely publish them; 0.52 inner and 0.53 outer are the usual assumption
#   for deep-groove ball bearings (Harris). Entries that use these defaults say so.
# - diametral_clearance_um: the catalog's radial internal clearance (total radial play,
#   "Pd"). The model's per-ball gap is half of it, shared equally by both contacts.
# - material: shared by balls and rings.

materials:
  bearing_steel:
    youngs_modulus_gpa: 208.0
    poisson_ratio: 0.3
    density_kg_m3: 7850.0

bearings:
  SKF-6205:
    description: "SKF 6205-2RS JEM, CWRU rig drive end (25 x 52 x 15 mm)"
    source: "CWRU Bearing Data Center; geometry 0.3126 in ball, 1.537 in pitch"
    balls: 9
    ball_diameter_mm: 7.94004      # 0.3126 in
    pitch_diameter_mm: 39.03980    # 1.537 in
    contact_angle_deg: 0.0
    conformity_inner: 0.52         # assumed (not published)
    conformity_outer: 0.53         # assumed (not published)
    diametral_clearance_um: 10.0   # mid of the CN class for this bore
    material: bearing_steel

  SKF-6203:
    description: "SKF 6203-2RS JEM, CWRU rig fan end (17 x 40 x 12 mm)"
    source: "CWRU Bearing Data Center; geometry 0.2656 in ball, 1.122 in pitch"
    balls: 8
    ball_diameter_mm: 6.74624      # 0.2656 in
    pitch_diameter_mm: 28.49880    # 1.122 in
    contact_angle_deg: 0.0
    conformity_inner: 0.52         # assumed
    conformity_outer: 0.53         # assumed
    diametral_clearance_um: 10.0
    material: bearing_steel

  MFPT:
    description: "MFPT test bearing (8 rollers)"
    source: "MFPT data set: roller 0.235 in, pitch 1.245 in, contact angle 0"
    balls: 8
    ball_diameter_mm: 5.96900      # 0.235 in
    pitch_diameter_mm: 31.62300    # 1.245 in
    contact_angle_deg: 0.0
    conformity_inner: 0.52         # assumed
    conformity_outer: 0.53         # assumed
    diametral_clearance_um: 10.0   # assumed
    material: bearing_steel

  DFM-85:
    description: "The article's 7-ball test bearing (geometry reconstructed)"
    source: >-
      RECONSTRUCTED, not the article's Table 1 (missing from our copy). The article's
      theoretical BPFI of 68.44 Hz at 900 r/min gives BPFI/f_r = 4.5627, so with 7 balls
      d cos(alpha)/D = 2*4.5627/7 - 1 = 0.303629. We take a 5/16 in ball (7.9375 mm) and
      the pitch diameter that gives that ratio. Kinematics are exact; stiffness and mass
      are plausible, not the article's.
    balls: 7
    ball_diameter_mm: 7.9375
    pitch_diameter_mm: 26.14206    # 7.9375 / 0.303629
    contact_angle_deg: 0.0
    conformity_inner: 0.52         # assumed
    conformity_outer: 0.53         # assumed
    diametral_clearance_um: 10.0   # assumed
    material: bearing_steel

  # Common 62xx sizes: typical ball complements; check against the manufacturer's data
  # for a given make before relying on fault frequencies to better than ~1 %.
  SKF-6204:
    description: "6204 (20 x 47 x 14 mm), typical geometry"
    source: "typical catalogue geometry (8 x 5/16 in balls)"
    balls: 8
    ball_diameter_mm: 7.9375
    pitch_diameter_mm: 33.5
    contact_angle_deg: 0.0
    conformity_inner: 0.52
    conformity_outer: 0.53
    diametral_clearance_um: 10.0
    material: bearing_steel

  SKF-6206:
    description: "6206 (30 x 62 x 16 mm), typical geometry"
    source: "typical catalogue geometry (9 x 3/8 in balls)"
    balls: 9
    ball_diameter_mm: 9.525
    pitch_diameter_mm: 46.0
    contact_angle_deg: 0.0
    conformity_inner: 0.52
    conformity_outer: 0.53
    diametral_clearance_um: 13.0
    material: bearing_steel

  SKF-6207:
    description: "6207 (35 x 72 x 17 mm), typical geometry"
    source: "typical catalogue geometry (9 x 7/16 in balls)"
    balls: 9
    ball_diameter_mm: 11.1125
    pitch_diameter_mm: 53.5
    contact_angle_deg: 0.0
    conformity_inner: 0.52
    conformity_outer: 0.53
    diametral_clearance_um: 14.0
    material: bearing_steel

  SKF-6208:
    description: "6208 (40 x 80 x 18 mm), typical geometry"
    source: "typical catalogue geometry (9 x 15/32 in balls)"
    balls: 9
    ball_diameter_mm: 11.90625
    pitch_diameter_mm: 60.0
    contact_angle_deg: 0.0
    conformity_inner: 0.52
    conformity_outer: 0.53
    diametral_clearance_um: 15.0
    material: bearing_steel

  ISO-16281-EXAMPLE:
    description: "Static-deflection check case (ISO/TS 16281 style data)"
    source: "6 balls, Dw 11.1 mm, Dpw 43.5 mm, ri 5.772 mm, re 5.883 mm"
    balls: 6
    ball_diameter_mm: 11.1
    pitch_diameter_mm: 43.5
    contact_angle_deg: 0.0
    conformity_inner: 0.52        # 5.772 / 11.1
    conformity_outer: 0.53        # 5.883 / 11.1
    diametral_clearance_um: 0.0
    material: bearing_steel

  PRONOSTIA:
    description: "FEMTO-ST PRONOSTIA test bearing (20 x 32 x 7 mm), IEEE PHM 2012 challenge"
    source: >-
      Challenge document, appendix A.1: 13 balls of 3.5 mm, pitch diameter 25.6 mm, contact
      angle not stated (0 assumed); BPFO 168.3 Hz, BPFI 221.7 Hz at 1800 r/min.
    balls: 13
    ball_diameter_mm: 3.5
    pitch_diameter_mm: 25.6
    contact_angle_deg: 0.0
    conformity_inner: 0.52         # assumed (not published)
    conformity_outer: 0.53         # assumed (not published)
    diametral_clearance_um: 10.0   # assumed
    material: bearing_steel
