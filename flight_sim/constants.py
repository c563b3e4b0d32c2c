"""Physical constants, each with its source.  Every module takes its constants from here.

All values SI.  Each name ends in its unit: ``MPS2`` m/s², ``M`` m, ``JPKGK`` J/(kg K), ``ND``
non-dimensional, ``K`` kelvin, ``PA`` pascal, ``KGPM3`` kg/m³, ``KGPMSK05`` kg/(m s K^0.5),
``JPKMOLK`` J/(kmol K), ``KGPKMOL`` kg/kmol.
"""

#: Standard gravity [m/s^2] (CGPM 1901; US Standard Atmosphere 1976, Table 2).
G0_MPS2 = 9.80665
#: The seeds' rounded gravity [m/s^2] (seed 000 numerical application, seed 001 747 model).
G0_SEED_MPS2 = 9.81
#: Effective Earth radius for geopotential altitude [m] (US76, r0 = 6 356 766 m).
EARTH_RADIUS_US76_M = 6_356_766.0
#: Gas constant of dry air [J/(kg K)] (US76: R* / M0 = 8314.32 / 28.9644).
R_AIR_JPKGK = 8314.32 / 28.9644
#: Ratio of specific heats of air [-] (US76).
GAMMA_AIR_ND = 1.40
#: Sea-level standard temperature [K], pressure [Pa], density [kg/m^3] (US76).
T0_SL_K = 288.15
P0_SL_PA = 101_325.0
RHO0_SL_KGPM3 = 1.225
#: Sutherland's law constants for dynamic viscosity (US76): mu = beta T^1.5 / (T + S),
#: beta [kg/(m s K^0.5)], S [K].
SUTHERLAND_BETA_KGPMSK05 = 1.458e-6
SUTHERLAND_S_K = 110.4
#: One international foot [m] (exact).
FT_M = 0.3048
#: US76 universal gas constant R* [J/(kmol K)] and sea-level mean molecular weight M0 [kg/kmol]
#: (U.S. Standard Atmosphere 1976, Table 2; R_AIR_JPKGK above is their ratio).
R_STAR_US76_JPKMOLK = 8314.32
M0_US76_KGPKMOL = 28.9644
#: US76 limits of the lower atmosphere [m] geometric: -5 km .. 86 km (86 km = 84 852 m', Table 4).
US76_MIN_ALTITUDE_M = -5_000.0
US76_MAX_ALTITUDE_M = 86_000.0
#: US76 layer base geopotential heights H_b [m'] and molecular-scale temperature gradients L_M,b
#: [K/m'] of the seven layers 0..6 (Table 4).
US76_H_BASE_M = (0.0, 11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0, 84_852.0)
US76_LAPSE_K_PER_M = (-0.0065, 0.0, 0.0010, 0.0028, 0.0, -0.0028, -0.0020)
