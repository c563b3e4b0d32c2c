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
