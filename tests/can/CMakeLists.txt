# Bus protocol: CRC, signal packing, encode/decode, E2E checker, and DBC <-> C++ agreement.
fmp_add_test(test_can
  SOURCES test_crc.cpp test_signals.cpp test_messages.cpp test_e2e.cpp test_dbc.cpp
  LIBS fmp::firmware_strict)
