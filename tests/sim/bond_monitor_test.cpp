// The bond rules (BondParameters) on hand-made contact histories.
#include <gtest/gtest.h>

#include "bondline/sim/bond_monitor.hpp"

namespace bondline::sim {
namespace {

BondParameters quickResin() {
  BondParameters resin;
  resin.required_overlap = 0.5;
  resin.worklife_s = 60.0;
  resin.cure_s = 10.0;
  resin.force_min_n = 2.0;
  resin.force_max_n = 10.0;
  resin.max_interruption_s = 1.0;
  return resin;
}

BondInputs pressing(double time_s, double force_n = 5.0, double overlap = 0.9) {
  BondInputs inputs;
  inputs.time_s = time_s;
  inputs.in_contact = true;
  inputs.face = 7;
  inputs.painted_fraction = overlap;
  inputs.paint_first_deposit_s = 0.0;
  inputs.normal_force_n = force_n;
  return inputs;
}

// Feeds `inputs_at(t)` every 10 ms from `from` to `to`.
template <class Inputs>
void feed(BondMonitor& monitor, double from, double to, Inputs inputs_at) {
  for (double t = from; t < to - 1e-9; t += 0.01) monitor.update(inputs_at(t), 0.01);
}

TEST(BondMonitor, GivenAFullCureOverPaintWhenReleasedThenTheBondForms) {
  BondMonitor monitor(quickResin());
  feed(monitor, 5.0, 15.2, [](double t) { return pressing(t); });
  EXPECT_EQ(monitor.record().state, BondState::cured);
  EXPECT_EQ(monitor.release(15.2).state, BondState::formed);
  EXPECT_DOUBLE_EQ(*monitor.record().contact_start_s, 5.0);
}

TEST(BondMonitor, GivenAnEarlyReleaseThenTheBondFailsSayingHowMuchCured) {
  BondMonitor monitor(quickResin());
  feed(monitor, 5.0, 10.0, [](double t) { return pressing(t); });
  const BondRecord& record = monitor.release(10.0);
  EXPECT_EQ(record.state, BondState::failed);
  EXPECT_NE(record.reason.find("released after 5.0 s of the 10.0 s cure"), std::string::npos) << record.reason;
}

TEST(BondMonitor, GivenShortInterruptionsThenTheyAreForgivenUpToTheTotal) {
  BondMonitor monitor(quickResin());
  // 0.5 s off the surface in the middle: forgiven, the cure just takes longer.
  feed(monitor, 0.0, 5.0, [](double t) { return pressing(t); });
  feed(monitor, 5.0, 5.5, [](double t) { BondInputs off = pressing(t); off.in_contact = false; return off; });
  feed(monitor, 5.5, 11.0, [](double t) { return pressing(t); });
  EXPECT_EQ(monitor.record().state, BondState::cured);
  EXPECT_NEAR(monitor.record().interruption_s, 0.5, 0.011);
}

TEST(BondMonitor, GivenTooMuchForceForTooLongThenTheCureFails) {
  BondMonitor monitor(quickResin());
  feed(monitor, 0.0, 2.0, [](double t) { return pressing(t); });
  feed(monitor, 2.0, 4.0, [](double t) { return pressing(t, 15.0); });
  EXPECT_EQ(monitor.record().state, BondState::failed);
  EXPECT_NE(monitor.record().reason.find("outside 2.0-10.0 N"), std::string::npos) << monitor.record().reason;
}

TEST(BondMonitor, GivenContactAfterTheWorklifeThenTheBondFailsWithThatReason) {
  BondMonitor monitor(quickResin());
  feed(monitor, 70.0, 71.0, [](double t) { return pressing(t); });
  EXPECT_EQ(monitor.record().state, BondState::failed);
  EXPECT_NE(monitor.record().reason.find("worklife"), std::string::npos) << monitor.record().reason;
}

TEST(BondMonitor, GivenTooLittlePaintUnderTheFaceThenNoCureStartsAndReleaseSaysWhy) {
  BondMonitor monitor(quickResin());
  feed(monitor, 0.0, 20.0, [](double t) { return pressing(t, 5.0, 0.3); });
  EXPECT_EQ(monitor.record().state, BondState::none);
  const BondRecord& record = monitor.release(20.0);
  EXPECT_EQ(record.state, BondState::failed);
  EXPECT_NE(record.reason.find("30 % over paint, needs 50 %"), std::string::npos) << record.reason;
}

}  // namespace
}  // namespace bondline::sim
