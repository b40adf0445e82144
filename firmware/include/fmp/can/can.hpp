// The hopper bus protocol, everything: frame, CRC, signals, E2E, messages.
#pragma once
#include "fmp/can/channel.hpp"
#include "fmp/can/crc8.hpp"
#include "fmp/can/e2e.hpp"
#include "fmp/can/frame.hpp"
#include "fmp/can/messages.hpp"
#include "fmp/can/signal.hpp"
