# General Dynamics F-16 (subsonic, low-fidelity model) of Stevens & Lewis, "Aircraft Control and
# Simulation", 2nd ed. (Wiley 2003), Chapter 3 and Appendix A (subroutines F16, ADC, TGEAR, PDOT, RTAU,
# THRUST, CX ... DNDR, DAMP), data from Nguyen et al., "Simulator study of stall/post-stall characteristics
# of a fighter airplane with relaxed longitudinal static stability", NASA TP-1538 (1979).
# Table-lookup aerodynamic model: flight_sim/aero/table_model.py; engine: flight_sim/propulsion_power_lag.py;
# atmosphere: flight_sim/atmosphere_stevens_lewis.py.  Data, units and checks: docs/f16.md.
#
# Digits: the book's tables as transcribed in AeroBenchVVPython (stanleybak, code/aerobench/lowlevel/*.py)
# and in lofi_F16_AeroData.c of the nlplant.c distribution (wcleithinking/F16-Simulation-C), compared entry
# by entry; where they differ the value of a third transcription (the book's Fortran in a public F16 repo,
# its original lines) decides, noted on the table.  The book's check case (Table 3.5-2) covers the choice
# made for C_l (test/unit/test_f16.py).
#
# Units: SI in this file except angles (degrees, converted on load) and the nondimensional coefficients.
# Conversions (exact): 1 ft = 0.3048 m, 1 lbf = 4.4482216152605 N, 1 slug = 14.5939029372 kg,
# 1 slug ft^2 = 1.35581794833 kg m^2.  Book values are given on each line.
# Axes: body FRD, the book's sign conventions, which are ours (flight_sim/aero/base.py): positive elevator
# trailing edge down (C_m < 0), positive aileron gives C_l < 0, positive rudder gives C_Y > 0, C_n < 0.
# Controls: the book's normalised deflections dail = ail/20 deg, drdr = rdr/30 deg are the gains below
# (1/20 deg = 2.8647890 /rad, 1/30 deg = 1.9098593 /rad).
type: fixed_wing
name: f16
mass_kg: 9299.8138        # W / g = 20,500 lb / 32.17 ft/s^2 = 637.2397 slug (book: RM = 1/m = 1.57e-3 /slug, rounded)
g_mps2: 9.805416           # book g = 32.17 ft/s^2
inertia:                    # book, slug ft^2 (x 1.35581794833)
  ixx_kgm2: 12874.8472      # Jx = 9,496
  iyy_kgm2: 75673.6230     # Jy = 55,814
  izz_kgm2: 85552.1125     # Jz = 63,100
  ixz_kgm2: 1331.4132       # Jxz = 982 (integral of x z dm, the book's and Etkin's sign)
atmosphere:
  model: stevens_lewis      # the book's ADC (flight_sim/atmosphere_stevens_lewis.py), not US76
nominal:
  altitude_m: 0.0           # book trim example: h = 0
  airspeed_mps: 153.0096      # VT = 502 ft/s (Table 3.6-3 first case)
validity:                   # range of the data (book: -10 <= alpha <= 45 deg, |beta| <= 30 deg, subsonic)
  alpha_min_deg: -10.0
  alpha_max_deg: 45.0
  beta_min_deg: -30.0
  beta_max_deg: 30.0
  mach_min: 0.0
  mach_max: 1.0             # the thrust table ends at Mach 1; the aero tables have no Mach axis (low-speed data)
actuators:                  # position limits: the book's subroutine headers (EL +-25, AIL +-21.5, RDR +-30 deg);
  elevator:                 # rates: the F-16 actuator models of the nlplant.c distribution (60, 80, 120 deg/s)
    min_deg: -25.0
    max_deg: 25.0
    rate_deg_s: 60.0
  aileron:
    min_deg: -21.5
    max_deg: 21.5
    rate_deg_s: 80.0
  rudder:
    min_deg: -30.0
    max_deg: 30.0
    rate_deg_s: 120.0
  throttle:
    min: 0.0
    max: 1.0
    rate_per_s: 10.0        # not in the book (its lag is the engine power lag below); fast enough not to matter
propulsion:
  model: power_lag          # TGEAR + PDOT/RTAU + THRUST (flight_sim/propulsion_power_lag.py)
  source: "Stevens & Lewis 2nd ed., App. A listing: THRUST table (lbf x 4.4482216152605), TGEAR, PDOT, RTAU"
  throttle_break: 0.77      # TGEAR: P_c = 64.94 thtl (thtl <= 0.77), 217.38 thtl - 117.38 above
  gear_low_pct: 64.94
  gear_high_pct: 217.38
  gear_high_offset_pct: 117.38
  angular_momentum_kgm2ps: 216.9309   # HE = 160 slug ft^2/s along +x
  altitude_m: [0, 3048, 6096, 9144, 12192, 15240]   # 0 ... 50,000 ft by 10,000
  mach: [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
  thrust_idle_n:                 # idle thrust [N], rows altitude 0..50,000 ft, columns Mach 0..1; book lbf:
    - [   4715.1149,    2824.6207,     266.8933,   -4537.1860,  -12010.1984,  -16013.5978]   # 1060, 635, 60, -1020, -2700, -3600
    - [   2980.3085,    1890.4942,     111.2055,    -756.1977,   -8451.6211,   -6227.5103]   # 670, 425, 25, -170, -1900, -1400
    - [   3914.4350,    3069.2729,    1534.6365,   -1334.4665,   -5782.6881,   -2646.6919]   # 880, 690, 345, -300, -1300, -595
    - [   5070.9726,    4492.7038,    3358.4073,    1556.8776,   -1098.7107,   -1521.2918]   # 1140, 1010, 755, 350, -247, -342
    - [   6672.3324,    5916.1347,    5026.4904,    4047.8817,    2668.9330,    -889.6443]   # 1500, 1330, 1130, 910, 600, -200
    - [   8273.6922,    7561.9767,    6783.5380,    6049.5814,    4893.0438,    3113.7551]   # 1860, 1700, 1525, 1360, 1100, 700
  thrust_mil_n:                 # military thrust [N], rows altitude 0..50,000 ft, columns Mach 0..1; book lbf:
    - [  56403.4501,   56403.4501,   56092.0746,   56225.5212,   55113.4658,   51955.2285]   # 12680, 12680, 12610, 12640, 12390, 11680
    - [  40701.2278,   40701.2278,   41421.8397,   43766.0525,   45265.1032,   43806.0865]   # 9150, 9150, 9312, 9839, 10176, 9848
    - [  27578.9740,   28081.6231,   29402.7449,   31537.8913,   34473.7175,   35808.1840]   # 6200, 6313, 6610, 7090, 7750, 8050
    - [  17570.4754,   17970.8153,   19082.8707,   20728.7127,   23664.5390,   27134.1519]   # 3950, 4040, 4290, 4660, 5320, 6100
    - [  10898.1430,   10987.1074,   11565.3762,   12632.9494,   14456.7202,   16903.2421]   # 2450, 2470, 2600, 2840, 3250, 3800
    - [   6227.5103,    6227.5103,    6939.2257,    7384.0479,    8585.0677,   10275.3919]   # 1400, 1400, 1560, 1660, 1930, 2310
  thrust_max_n:                 # maximum thrust [N], rows altitude 0..50,000 ft, columns Mach 0..1; book lbf:
    - [  88964.4323,   95280.9070,  100974.6307,  107824.8920,  115965.1375,  128491.3296]   # 20000, 21420, 22700, 24240, 26070, 28886
    - [  66723.3242,   69837.0794,   74997.0164,   84115.8707,   93746.2705,  103728.0798]   # 15000, 15700, 16860, 18910, 21075, 23319
    - [  48040.7934,   49931.2876,   54490.7148,   61207.5294,   71060.3403,   81402.4556]   # 10800, 11225, 12250, 13760, 15975, 18300
    - [  31137.5513,   32574.3269,   36270.7991,   41301.7377,   49441.9833,   59979.8203]   # 7000, 7323, 8154, 9285, 11115, 13484
    - [  17792.8865,   19727.8629,   22241.1081,   25354.8632,   30514.8003,   38441.5312]   # 4000, 4435, 5000, 5700, 6860, 8642
    - [  11120.5540,   11565.3762,   12610.7083,   14301.0325,   17570.4754,   22494.6567]   # 2500, 2600, 2835, 3215, 3950, 5057
aero:
  model: table
  s_ref_m2: 27.870912       # S = 300 ft^2
  b_ref_m: 9.1440           # b = 30 ft
  c_ref_m: 3.450336         # cbar = 11.32 ft
  x_ref_m: -1.2076176       # reference CG 0.35 cbar aft of the MAC leading edge (datum), positive forward
  x_cg_m: -1.2076176        # current CG (the book's trims: 0.35 cbar; the check case: 0.4 cbar)
  out_of_range: extrapolate  # the book's subroutines extrapolate linearly from the end cells
  tables:
    cx:
      source: "Stevens & Lewis 2nd ed., App. A listing: CX(alpha, el)"
      axes: [elevator_deg, alpha_deg]
      elevator_deg: [-24, -12, 0, 12, 24]
      alpha_deg: [-10, -5, 0, 5, 10, 15, 20, 25, 30, 35, 40, 45]
      values:
        - [ -0.099,  -0.081,  -0.081,  -0.063,  -0.025,   0.044,   0.097,   0.113,   0.145,   0.167,   0.174,   0.166]
        - [ -0.048,  -0.038,  -0.040,  -0.021,   0.016,   0.083,   0.127,   0.137,   0.162,   0.177,   0.179,   0.167]
        - [ -0.022,  -0.020,  -0.021,  -0.004,   0.032,   0.094,   0.128,   0.130,   0.154,   0.161,   0.155,   0.138]
        - [ -0.040,  -0.038,  -0.039,  -0.025,   0.006,   0.062,   0.087,   0.085,   0.100,   0.110,   0.104,   0.091]
        - [ -0.083,  -0.073,  -0.076,  -0.072,  -0.046,   0.012,   0.024,   0.025,   0.043,   0.053,   0.047,   0.040]
    cz:
      source: "Stevens & Lewis 2nd ed., App. A listing: CZ(alpha); AeroBenchVV has -.415/-1.355 at 5/20 deg, lofi and the Fortran -.416/-1.366"
      axes: [alpha_deg]
      alpha_deg: [-10, -5, 0, 5, 10, 15, 20, 25, 30, 35, 40, 45]
      values: [  0.770,   0.241,  -0.100,  -0.416,  -0.731,  -1.053,  -1.366,  -1.646,  -1.917,  -2.120,  -2.248,  -2.229]
    cm:
      source: "Stevens & Lewis 2nd ed., App. A listing: CM(alpha, el)"
      axes: [elevator_deg, alpha_deg]
      elevator_deg: [-24, -12, 0, 12, 24]
      alpha_deg: [-10, -5, 0, 5, 10, 15, 20, 25, 30, 35, 40, 45]
      values:
        - [  0.205,   0.168,   0.186,   0.196,   0.213,   0.251,   0.245,   0.238,   0.252,   0.231,   0.198,   0.192]
        - [  0.081,   0.077,   0.107,   0.110,   0.110,   0.141,   0.127,   0.119,   0.133,   0.108,   0.081,   0.093]
        - [ -0.046,  -0.020,  -0.009,  -0.005,  -0.006,   0.010,   0.006,  -0.001,   0.014,   0.000,  -0.013,   0.032]
        - [ -0.174,  -0.145,  -0.121,  -0.127,  -0.129,  -0.102,  -0.097,  -0.113,  -0.087,  -0.084,  -0.069,  -0.006]
        - [ -0.259,  -0.202,  -0.184,  -0.193,  -0.199,  -0.150,  -0.160,  -0.167,  -0.104,  -0.076,  -0.041,  -0.005]
    cl:
      source: "Stevens & Lewis 2nd ed., App. A listing: CL(alpha, |beta|) (odd in beta) as in lofi_F16_AeroData.c"
      axes: [abs_beta_deg, alpha_deg]
      abs_beta_deg: [0, 5, 10, 15, 20, 25, 30]
      alpha_deg: [-10, -5, 0, 5, 10, 15, 20, 25, 30, 35, 40, 45]
      values:
        - [  0.000,   0.000,   0.000,   0.000,   0.000,   0.000,   0.000,   0.000,   0.000,   0.000,   0.000,   0.000]
        - [ -0.001,  -0.004,  -0.008,  -0.012,  -0.016,  -0.019,  -0.020,  -0.020,  -0.015,  -0.008,  -0.013,  -0.015]
        - [ -0.003,  -0.009,  -0.017,  -0.024,  -0.030,  -0.034,  -0.040,  -0.037,  -0.016,  -0.002,  -0.010,  -0.019]
        - [ -0.001,  -0.010,  -0.020,  -0.030,  -0.039,  -0.044,  -0.050,  -0.049,  -0.023,  -0.006,  -0.014,  -0.027]
        - [  0.000,  -0.010,  -0.022,  -0.034,  -0.047,  -0.046,  -0.059,  -0.061,  -0.033,  -0.036,  -0.035,  -0.035]
        - [  0.007,  -0.010,  -0.023,  -0.034,  -0.049,  -0.046,  -0.068,  -0.071,  -0.060,  -0.058,  -0.062,  -0.059]
        - [  0.009,  -0.011,  -0.023,  -0.037,  -0.050,  -0.047,  -0.074,  -0.079,  -0.091,  -0.076,  -0.077,  -0.076]
    cn:
      source: "Stevens & Lewis 2nd ed., App. A listing: CN(alpha, |beta|) (odd in beta)"
      axes: [abs_beta_deg, alpha_deg]
      abs_beta_deg: [0, 5, 10, 15, 20, 25, 30]
      alpha_deg: [-10, -5, 0, 5, 10, 15, 20, 25, 30, 35, 40, 45]
      values:
        - [  0.000,   0.000,   0.000,   0.000,   0.000,   0.000,   0.000,   0.000,   0.000,   0.000,   0.000,   0.000]
        - [  0.018,   0.019,   0.018,   0.019,   0.019,   0.018,   0.013,   0.007,   0.004,  -0.014,  -0.017,  -0.033]
        - [  0.038,   0.042,   0.042,   0.042,   0.043,   0.039,   0.030,   0.017,   0.004,  -0.035,  -0.047,  -0.057]
        - [  0.056,   0.057,   0.059,   0.058,   0.058,   0.053,   0.032,   0.012,   0.002,  -0.046,  -0.071,  -0.073]
        - [  0.064,   0.077,   0.076,   0.074,   0.073,   0.057,   0.029,   0.007,   0.012,  -0.034,  -0.065,  -0.041]
        - [  0.074,   0.086,   0.093,   0.089,   0.080,   0.062,   0.049,   0.022,   0.028,  -0.012,  -0.002,  -0.013]
        - [  0.079,   0.090,   0.106,   0.106,   0.096,   0.080,   0.068,   0.030,   0.064,   0.015,   0.011,  -0.001]
    dlda:
      source: "Stevens & Lewis 2nd ed., App. A listing: DLDA(alpha, beta)"
      axes: [beta_deg, alpha_deg]
      beta_deg: [-30, -20, -10, 0, 10, 20, 30]
      alpha_deg: [-10, -5, 0, 5, 10, 15, 20, 25, 30, 35, 40, 45]
      values:
        - [ -0.041,  -0.052,  -0.053,  -0.056,  -0.050,  -0.056,  -0.082,  -0.059,  -0.042,  -0.038,  -0.027,  -0.017]
        - [ -0.041,  -0.053,  -0.053,  -0.053,  -0.050,  -0.051,  -0.066,  -0.043,  -0.038,  -0.027,  -0.023,  -0.016]
        - [ -0.042,  -0.053,  -0.052,  -0.051,  -0.049,  -0.049,  -0.043,  -0.035,  -0.026,  -0.016,  -0.018,  -0.014]
        - [ -0.040,  -0.052,  -0.051,  -0.052,  -0.048,  -0.048,  -0.042,  -0.037,  -0.031,  -0.026,  -0.017,  -0.012]
        - [ -0.043,  -0.049,  -0.048,  -0.049,  -0.043,  -0.042,  -0.042,  -0.036,  -0.025,  -0.021,  -0.016,  -0.011]
        - [ -0.044,  -0.048,  -0.048,  -0.047,  -0.042,  -0.041,  -0.020,  -0.028,  -0.013,  -0.014,  -0.011,  -0.010]
        - [ -0.043,  -0.049,  -0.047,  -0.045,  -0.042,  -0.037,  -0.003,  -0.013,  -0.010,  -0.003,  -0.007,  -0.008]
    dldr:
      source: "Stevens & Lewis 2nd ed., App. A listing: DLDR(alpha, beta)"
      axes: [beta_deg, alpha_deg]
      beta_deg: [-30, -20, -10, 0, 10, 20, 30]
      alpha_deg: [-10, -5, 0, 5, 10, 15, 20, 25, 30, 35, 40, 45]
      values:
        - [  0.005,   0.017,   0.014,   0.010,  -0.005,   0.009,   0.019,   0.005,  -0.000,  -0.005,  -0.011,   0.008]
        - [  0.007,   0.016,   0.014,   0.014,   0.013,   0.009,   0.012,   0.005,   0.000,   0.004,   0.009,   0.007]
        - [  0.013,   0.013,   0.011,   0.012,   0.011,   0.009,   0.008,   0.005,  -0.002,   0.005,   0.003,   0.005]
        - [  0.018,   0.015,   0.015,   0.014,   0.014,   0.014,   0.014,   0.015,   0.013,   0.011,   0.006,   0.001]
        - [  0.015,   0.014,   0.013,   0.013,   0.012,   0.011,   0.011,   0.010,   0.008,   0.008,   0.007,   0.003]
        - [  0.021,   0.011,   0.010,   0.011,   0.010,   0.009,   0.008,   0.010,   0.006,   0.005,   0.000,   0.001]
        - [  0.023,   0.010,   0.011,   0.011,   0.011,   0.010,   0.008,   0.010,   0.006,   0.014,   0.020,   0.000]
    dnda:
      source: "Stevens & Lewis 2nd ed., App. A listing: DNDA(alpha, beta)"
      axes: [beta_deg, alpha_deg]
      beta_deg: [-30, -20, -10, 0, 10, 20, 30]
      alpha_deg: [-10, -5, 0, 5, 10, 15, 20, 25, 30, 35, 40, 45]
      values:
        - [  0.001,  -0.027,  -0.017,  -0.013,  -0.012,  -0.016,   0.001,   0.017,   0.011,   0.017,   0.008,   0.016]
        - [  0.002,  -0.014,  -0.016,  -0.016,  -0.014,  -0.019,  -0.021,   0.002,   0.012,   0.016,   0.015,   0.011]
        - [ -0.006,  -0.008,  -0.006,  -0.006,  -0.005,  -0.008,  -0.005,   0.007,   0.004,   0.007,   0.006,   0.006]
        - [ -0.011,  -0.011,  -0.010,  -0.009,  -0.008,  -0.006,   0.000,   0.004,   0.007,   0.010,   0.004,   0.010]
        - [ -0.015,  -0.015,  -0.014,  -0.012,  -0.011,  -0.008,  -0.002,   0.002,   0.006,   0.012,   0.011,   0.011]
        - [ -0.024,  -0.010,  -0.004,  -0.002,  -0.001,   0.003,   0.014,   0.006,  -0.001,   0.004,   0.004,   0.006]
        - [ -0.022,   0.002,  -0.003,  -0.005,  -0.003,  -0.001,  -0.009,  -0.009,  -0.001,   0.003,  -0.002,   0.001]
    dndr:
      source: "Stevens & Lewis 2nd ed., App. A listing: DNDR(alpha, beta)"
      axes: [beta_deg, alpha_deg]
      beta_deg: [-30, -20, -10, 0, 10, 20, 30]
      alpha_deg: [-10, -5, 0, 5, 10, 15, 20, 25, 30, 35, 40, 45]
      values:
        - [ -0.018,  -0.052,  -0.052,  -0.052,  -0.054,  -0.049,  -0.059,  -0.051,  -0.030,  -0.037,  -0.026,  -0.013]
        - [ -0.028,  -0.051,  -0.043,  -0.046,  -0.045,  -0.049,  -0.057,  -0.052,  -0.030,  -0.033,  -0.030,  -0.008]
        - [ -0.037,  -0.041,  -0.038,  -0.040,  -0.040,  -0.038,  -0.037,  -0.030,  -0.027,  -0.024,  -0.019,  -0.013]
        - [ -0.048,  -0.045,  -0.045,  -0.045,  -0.044,  -0.045,  -0.047,  -0.048,  -0.049,  -0.045,  -0.033,  -0.016]
        - [ -0.043,  -0.044,  -0.041,  -0.041,  -0.040,  -0.038,  -0.034,  -0.035,  -0.035,  -0.029,  -0.022,  -0.009]
        - [ -0.052,  -0.034,  -0.036,  -0.036,  -0.035,  -0.028,  -0.024,  -0.023,  -0.020,  -0.016,  -0.010,  -0.014]
        - [ -0.062,  -0.034,  -0.027,  -0.028,  -0.027,  -0.027,  -0.023,  -0.023,  -0.019,  -0.009,  -0.025,  -0.010]
    cxq:
      source: "Stevens & Lewis 2nd ed., App. A listing: DAMP CXQ(alpha); lofi has +.110 at -5 deg (typo)"
      axes: [alpha_deg]
      alpha_deg: [-10, -5, 0, 5, 10, 15, 20, 25, 30, 35, 40, 45]
      values: [ -0.267,  -0.110,   0.308,   1.340,   2.080,   2.910,   2.760,   2.050,   1.500,   1.490,   1.830,   1.210]
    cyr:
      source: "Stevens & Lewis 2nd ed., App. A listing: DAMP CYR(alpha)"
      axes: [alpha_deg]
      alpha_deg: [-10, -5, 0, 5, 10, 15, 20, 25, 30, 35, 40, 45]
      values: [  0.882,   0.852,   0.876,   0.958,   0.962,   0.974,   0.819,   0.483,   0.590,   1.210,  -0.493,  -1.040]
    cyp:
      source: "Stevens & Lewis 2nd ed., App. A listing: DAMP CYP(alpha); -2.27 at 45 deg as printed (Morelli reads -.227)"
      axes: [alpha_deg]
      alpha_deg: [-10, -5, 0, 5, 10, 15, 20, 25, 30, 35, 40, 45]
      values: [ -0.108,  -0.108,  -0.188,   0.110,   0.258,   0.226,   0.344,   0.362,   0.611,   0.529,   0.298,  -2.270]
    czq:
      source: "Stevens & Lewis 2nd ed., App. A listing: DAMP CZQ(alpha)"
      axes: [alpha_deg]
      alpha_deg: [-10, -5, 0, 5, 10, 15, 20, 25, 30, 35, 40, 45]
      values: [ -8.800, -25.800, -28.900, -31.400, -31.200, -30.700, -27.700, -28.200, -29.000, -29.800, -38.300, -35.300]
    clr:
      source: "Stevens & Lewis 2nd ed., App. A listing: DAMP CLR(alpha)"
      axes: [alpha_deg]
      alpha_deg: [-10, -5, 0, 5, 10, 15, 20, 25, 30, 35, 40, 45]
      values: [ -0.126,  -0.026,   0.063,   0.113,   0.208,   0.230,   0.319,   0.437,   0.680,   0.100,   0.447,  -0.330]
    clp:
      source: "Stevens & Lewis 2nd ed., App. A listing: DAMP CLP(alpha)"
      axes: [alpha_deg]
      alpha_deg: [-10, -5, 0, 5, 10, 15, 20, 25, 30, 35, 40, 45]
      values: [ -0.360,  -0.359,  -0.443,  -0.420,  -0.383,  -0.375,  -0.329,  -0.294,  -0.230,  -0.210,  -0.120,  -0.100]
    cmq:
      source: "Stevens & Lewis 2nd ed., App. A listing: DAMP CMQ(alpha); -.540 at -5 deg as printed (Morelli reads -5.40)"
      axes: [alpha_deg]
      alpha_deg: [-10, -5, 0, 5, 10, 15, 20, 25, 30, 35, 40, 45]
      values: [ -7.210,  -0.540,  -5.230,  -5.260,  -6.110,  -6.640,  -5.690,  -6.000,  -6.200,  -6.400,  -6.600,  -6.000]
    cnr:
      source: "Stevens & Lewis 2nd ed., App. A listing: DAMP CNR(alpha)"
      axes: [alpha_deg]
      alpha_deg: [-10, -5, 0, 5, 10, 15, 20, 25, 30, 35, 40, 45]
      values: [ -0.380,  -0.363,  -0.378,  -0.386,  -0.370,  -0.453,  -0.550,  -0.582,  -0.595,  -0.637,  -1.020,  -0.840]
    cnp:
      source: "Stevens & Lewis 2nd ed., App. A listing: DAMP CNP(alpha)"
      axes: [alpha_deg]
      alpha_deg: [-10, -5, 0, 5, 10, 15, 20, 25, 30, 35, 40, 45]
      values: [  0.061,   0.052,   0.052,  -0.012,  -0.013,  -0.024,   0.050,   0.150,   0.130,   0.158,   0.240,   0.150]
  coefficients:             # C = sum of gain * table * factors (flight_sim/aero/table_model.py)
    cx:
      - {table: cx}
      - {table: cxq, factors: [q_hat]}
    cy:                     # CY = -.02 beta_deg + .021 dail + .086 drdr
      - {gain: -1.1459156, factors: [beta]}        # -.02 /deg x 57.29578 deg/rad
      - {gain: 0.060160569, factors: [aileron]}     # .021 / (20 deg in rad)
      - {gain: 0.16424790, factors: [rudder]}       # .086 / (30 deg in rad)
      - {table: cyr, factors: [r_hat]}
      - {table: cyp, factors: [p_hat]}
    cz:                     # CZ = CZ(alpha) (1 - (beta/57.3)^2) - .19 el/25 deg
      - {table: cz, factors: [one_minus_beta_sq]}
      - {gain: -0.43544792, factors: [elevator]}    # -.19 / (25 deg in rad)
      - {table: czq, factors: [q_hat]}
    cl:
      - {table: cl, factors: [sign_beta]}
      - {table: dlda, factors: [aileron], gain: 2.8647890}   # dail = ail / 20 deg
      - {table: dldr, factors: [rudder], gain: 1.9098593}    # drdr = rdr / 30 deg
      - {table: clr, factors: [r_hat]}
      - {table: clp, factors: [p_hat]}
    cm:                     # + CZ (xcgr - xcg): the plant's CG transfer (x_ref_m, x_cg_m)
      - {table: cm}
      - {table: cmq, factors: [q_hat]}
    cn:                     # - CY (xcgr - xcg) cbar/b: the plant's CG transfer
      - {table: cn, factors: [sign_beta]}
      - {table: dnda, factors: [aileron], gain: 2.8647890}
      - {table: dndr, factors: [rudder], gain: 1.9098593}
      - {table: cnr, factors: [r_hat]}
      - {table: cnp, factors: [p_hat]}
