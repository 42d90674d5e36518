# Invalid on purpose: negative density.
name: worley_table1
source: 'Worley & La Saponara 2008, Table 1, exactly as given: theta 37.5 deg, phi
  29 deg, delta 17.5 deg, gamma 1.4 t/m3, Bekker n 0.7, k_c 5.27 kN/m^(n+1), k_phi
  1515.04 kN/m^(n+2) (Wong''s sandy loam LLL, 15 %). Not in Table 1: cohesion, taken
  from the same Wong row (1.72 kPa); adhesion and surcharge 0.'
moisture_pct: 15.0
density: -1400.0
phi_deg: 29.0
delta_deg: 17.5
cohesion: 1720.0
adhesion: 0.0
surcharge: 0.0
repose_deg: 37.5
bekker_n: 0.7
bekker_kc: 5270.0
bekker_kphi: 1515040.0
