#include "semiactive/io/ecu_counters_json.hpp"

#include <gtest/gtest.h>

namespace semiactive::io {
namespace {

TEST(EcuCountersJson, EveryCounterUnderItsName) {
  ecu_link::EcuCounters c;
  c.received = 1;
  c.answered = 2;
  c.malformed = 3;
  c.bad_version = 4;
  c.bad_checksum = 5;
  c.foreign_sender = 6;
  c.no_session = 7;
  c.config_mismatch = 8;
  c.stale = 9;
  c.out_of_window = 10;
  c.sequence_gaps = 11;
  c.watchdog_trips = 12;
  c.last_watchdog_reaction_ms = 13.5;
  c.compute_us_max = 14.25;
  const nlohmann::json j = to_json(c);
  EXPECT_EQ(j.size(), 14u);
  long expected = 1;
  for (const char* key :
       {"received", "answered", "malformed", "bad_version", "bad_checksum", "foreign_sender", "no_session",
        "config_mismatch", "stale", "out_of_window", "sequence_gaps", "watchdog_trips"})
    EXPECT_EQ(j.at(key).get<long>(), expected++) << key;
  EXPECT_EQ(j.at("last_watchdog_reaction_ms").get<double>(), 13.5);
  EXPECT_EQ(j.at("compute_us_max").get<double>(), 14.25);
}

}  // namespace
}  // namespace semiactive::io
