# The sidelink: LTE-V2X Mode 4 library and the cp-chemu daemon.
