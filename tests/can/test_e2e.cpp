#include <catch2/catch.hpp>

#include <cstdint>

#include "fmp/can/can.hpp"

using namespace fmp::can;

TEST_CASE("TxCounter counts 0..15 and wraps", "[can][e2e]") {
  TxCounter c;
  for (int i = 0; i < 40; ++i) CHECK(c.next() == i % 16);
}

TEST_CASE("E2E checker: initial, ok, repeated, lost, wrong sequence", "[can][e2e]") {
  E2EChecker e{E2EConfig{3, 0, 0}};
  CHECK(e.timed_out(0));
  CHECK(e.check(5, 100, 100) == E2EStatus::initial);
  CHECK(e.check(6, 200, 200) == E2EStatus::ok);
  CHECK(e.check(6, 300, 300) == E2EStatus::repeated);       // duplicate
  CHECK(e.check(7, 400, 400) == E2EStatus::ok);
  CHECK(e.check(9, 500, 500) == E2EStatus::ok_some_lost);   // one lost
  CHECK(e.lost_frames() == 1);
  CHECK(e.check(12, 600, 600) == E2EStatus::ok_some_lost);  // two lost: delta 3 = max
  CHECK(e.check(0, 700, 700) == E2EStatus::wrong_sequence); // delta 4 > max
  CHECK(e.check(1, 800, 800) == E2EStatus::ok);             // resynchronised
  CHECK(e.check(15, 900, 900) == E2EStatus::wrong_sequence);// went backwards (out of order)
  CHECK(e.check(0, 950, 950) == E2EStatus::ok);
  CHECK(e.count(E2EStatus::ok) == 4);
  CHECK(e.count(E2EStatus::repeated) == 1);
  CHECK(e.count(E2EStatus::wrong_sequence) == 2);
  CHECK(usable(E2EStatus::ok));
  CHECK(usable(E2EStatus::ok_some_lost));
  CHECK(usable(E2EStatus::initial));
  CHECK(!usable(E2EStatus::repeated));
  CHECK(!usable(E2EStatus::wrong_sequence));
  CHECK(!usable(E2EStatus::stale));
}

TEST_CASE("E2E checker: counter wrap 15 -> 0 is in sequence, many times over", "[can][e2e]") {
  E2EChecker e{E2EConfig{1, 0, 0}};
  TxCounter tx;
  CHECK(e.check(tx.next(), 0, 0) == E2EStatus::initial);
  for (int i = 1; i < 100; ++i) REQUIRE(e.check(tx.next(), 0, 0) == E2EStatus::ok);
  // max_delta 1: any loss is a wrong sequence.
  tx.next();
  CHECK(e.check(tx.next(), 0, 0) == E2EStatus::wrong_sequence);
  CHECK(e.check(tx.next(), 0, 0) == E2EStatus::ok);
}

TEST_CASE("E2E checker: out-of-order pair", "[can][e2e]") {
  E2EChecker e{E2EConfig{3, 0, 0}};
  CHECK(e.check(3, 0, 0) == E2EStatus::initial);
  CHECK(e.check(5, 1, 1) == E2EStatus::ok_some_lost);   // 5 overtook 4
  CHECK(e.check(4, 2, 2) == E2EStatus::wrong_sequence); // the late 4 is not used
  CHECK(e.check(6, 3, 3) == E2EStatus::ok_some_lost);   // resync on 4 -> 6 is two ahead, usable
}

TEST_CASE("E2E checker: stale frames and reception timeouts", "[can][e2e]") {
  E2EConfig cfg;
  cfg.max_delta_counter = 2;
  cfg.timeout_us = 1000;
  cfg.max_age_us = 300;
  E2EChecker e{cfg};
  CHECK(e.check(0, 1000, 1010) == E2EStatus::initial);
  CHECK(!e.timed_out(1500));
  CHECK(e.check(1, 1500, 1900) == E2EStatus::stale);  // 400 us old when looked at
  CHECK(e.check(2, 1600, 1650) == E2EStatus::ok);     // tracking followed the stale frame
  CHECK(e.timed_out(2700));                           // nothing for > 1000 us
  // After a gap longer than the timeout the counter may have wrapped unseen: re-initialise,
  // even if the counter happens to look in sequence.
  CHECK(e.check(3, 2700, 2700) == E2EStatus::initial);
  CHECK(e.check(9, 2800, 2800) == E2EStatus::wrong_sequence);
  CHECK(e.count(E2EStatus::stale) == 1);
  e.reset();
  CHECK(!e.synchronised());
  CHECK(e.check(9, 3000, 3000) == E2EStatus::initial);
}

TEST_CASE("RxChannel: decode + E2E, only usable frames update the value", "[can][e2e]") {
  RxChannel<ApexState> rx{E2EConfig{3, 100000, 0}};
  TxChannel<ApexState> tx;
  CHECK(!rx.fresh(0));
  ApexState m{ApexMode::running, 1, 1.05, 0.5};
  const Frame f1 = tx.make(m);
  CHECK(rx.on_frame(f1, 10, 10).usable());
  CHECK(rx.latest().apex_seq == 1);
  CHECK(rx.on_frame(f1, 20, 20).e2e == E2EStatus::repeated);  // duplicated frame
  m.apex_seq = 2;
  Frame f2 = tx.make(m);
  Frame bad = f2;
  bad.data[4] ^= 1;
  CHECK(rx.on_frame(bad, 30, 30).decode == DecodeStatus::crc_mismatch);
  CHECK(rx.latest().apex_seq == 1);
  CHECK(rx.on_frame(f2, 40, 40).usable());
  CHECK(rx.latest().apex_seq == 2);
  Frame other = encode(GoalCommand{}, 0);
  CHECK(rx.on_frame(other, 50, 50).decode == DecodeStatus::wrong_id);
  CHECK(rx.accepted() == 2);
  CHECK(rx.rejected() == 2);  // the repeat and the corrupted frame; the foreign id is not counted
  CHECK(rx.fresh(50000));
  CHECK(!rx.fresh(200000));
}
