// The INS's automatic start takes the water current's initial estimate of the shared options
// (ekf.water_current.init_north_m_s, init_east_m_s), as the EKF does; without the model aiding
// it has no current states, which stay zero.
#include <gtest/gtest.h>

#include "asvnav/filter/ins.h"
#include "test_support.h"

namespace asvnav::filter {
namespace {

using S = StateID;

Ins started(const EkfOptions& shared, const InsOptions& opt) {
  Ins ins(shared, opt);
  ImuMeasurement m;
  m.t_ns = s_to_ns(1.0);
  m.accel_m_s2 = Vector3d(0.0, 0.0, -shared.gravity_m_s2);
  ins.process(m);
  ins.process(InclinometerMeasurement{m.t_ns, 0.0, 0.0});
  EXPECT_EQ(ins.process(test::fix_with_heading(m.t_ns)), Status::kApplied);
  EXPECT_TRUE(ins.initialised());
  return ins;
}

TEST(InsStart, TheCurrentStartsAtItsConfiguredEstimate) {
  EkfOptions shared;
  shared.init_current_north_m_s = 0.3;
  shared.init_current_east_m_s = -0.2;
  InsOptions opt;
  ASSERT_TRUE(opt.model_aiding);
  const Ins ins = started(shared, opt);
  EXPECT_EQ(ins.state().c_n, Vector2d(0.3, -0.2));
  const Estimate e = ins.estimate();
  EXPECT_EQ(e.x(S::kCurrent), 0.3);
  EXPECT_EQ(e.x(S::kCurrent + 1), -0.2);
  EXPECT_EQ(e.sigma(S::kCurrent), shared.init_sigma_current_m_s);

  opt.model_aiding = false;
  const Ins plain = started(shared, opt);
  EXPECT_EQ(plain.state().c_n, Vector2d::Zero());
}

} // namespace
} // namespace asvnav::filter
