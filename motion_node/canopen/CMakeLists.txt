# tt_canopen: the CiA 301 master subset (NMT, SYNC, SDO client, PDOs,
# heartbeat and EMCY consumers) and the CiA 402 drive profile.
tt_library(tt_canopen
  SOURCES src/sdo_client.cpp src/emcy.cpp src/names.cpp src/drive_setup.cpp
  DEPS tt_can tt_core fmt::fmt)
