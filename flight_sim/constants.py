"""Physical constants, each with its source.  Every module takes its constants from here.

All values SI.
"""

#: Standard gravity [m/s^2] (CGPM 1901; US Standard Atmosphere 1976, Table 2).
G0 = 9.80665
#: The seeds' rounded gravity [m/s^2] (seed 000 numerical application, seed 001 747 model).
G0_SEED = 9.81
#: Effective Earth radius for geopotential altitude [m] (US76, r0 = 6 356 766 m).
EARTH_RADIUS_US76 = 6_356_766.0
#: Gas constant of dry air [J/(kg K)] (US76: R* / M0 = 8314.32 / 28.9644).
R_AIR = 8314.32 / 28.9644
#: Ratio of specific heats of air [-] (US76).
GAMMA_AIR = 1.40
#: Sea-level standard temperature [K], pressure [Pa], density [kg/m^3] (US76).
T0_SL = 288.15
P0_SL = 101_325.0
RHO0_SL = 1.225
#: Sutherland's law constants for dynamic viscosity (US76): mu = beta T^1.5 / (T + S).
SUTHERLAND_BETA = 1.458e-6
SUTHERLAND_S = 110.4
#: Feet to metres (exact).
FT = 0.3048
#: US76 universal gas constant R* [J/(kmol K)] and sea-level mean molecular weight M0 [kg/kmol]
#: (U.S. Standard Atmosphere 1976, Table 2; R_AIR above is their ratio).
R_STAR_US76 = 8314.32
M0_US76 = 28.9644
#: US76 limits of the lower atmosphere [m] geometric: -5 km .. 86 km (86 km = 84 852 m', Table 4).
US76_MIN_ALTITUDE_M = -5_000.0
US76_MAX_ALTITUDE_M = 86_000.0
#: US76 layer base geopotential heights H_b [m'] and molecular-scale temperature gradients L_M,b [K/m']
#: of the seven layers 0..6 (Table 4).
US76_H_BASE_M = (0.0, 11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0, 84_852.0)
US76_LAPSE_K_PER_M = (-0.0065, 0.0, 0.0010, 0.0028, 0.0, -0.0028, -0.0020)
