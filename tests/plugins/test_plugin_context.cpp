// The design context through the plugin adapter, in-process: ABI 2.1 hands a model of any size (n states with
// names, A n x n, B n x 1, outputs q x n) and an ABI 2.0 plugin, which reads only the fixed 4-state fields, is
// refused another size with one line. Today's plants have 4 states, so these contexts are made by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>

#include "host/plugins.hpp"
#include "control/linear_model.hpp"

using namespace ipbench;

namespace {

ControllerContext context_with_states(int n) {
  ControllerContext c;
  c.plant.A = Eigen::MatrixXd(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) c.plant.A(i, j) = 10.0 * i + j + 0.5;  // every entry distinct: catches transposes
  c.plant.B = Eigen::VectorXd::LinSpaced(n, 1.0, static_cast<double>(n));
  c.plant.C = Eigen::MatrixXd::Identity(n, n);
  c.plant.D = Eigen::MatrixXd::Zero(n, 1);
  for (int i = 0; i < n; ++i) c.state_names.push_back("s" + std::to_string(i));
  if (n == 4) {  // the cart-pole itself: designs on it succeed
    c.plant = control::analytic_cartpole(control::CartPoleParameters{});
    c.state_names = {"x", "x_dot", "theta", "theta_dot"};
  }
  c.output_names = {"x", "theta"};
  c.output_matrix = Eigen::MatrixXd::Zero(2, n);
  c.output_matrix(0, 0) = 1.0;
  c.output_matrix(1, n - 1) = 2.0;
  c.noise_std = {0.0, 0.0};
  c.design_model = "analytic";
  return c;
}

ControllerPtr configured(const std::string& plugin, const ControllerContext& context) {
  const ControllerFactory f = host::load_plugin(plugin);
  ControllerPtr c = f.create();
  auto defaults_source = std::make_shared<ConfigSource>();
  defaults_source->file = f.default_source;
  ConfigBlock block(YAML::Node(), std::make_shared<ConfigSource>(), "controllers." + f.name,
                    load_yaml_string(f.default_yaml, f.default_source), defaults_source);
  c->configure(block, context);
  return c;
}

const Eigen::MatrixXd& gain(const DesignReport& r, const std::string& name) {
  const auto it = std::find_if(r.gains.begin(), r.gains.end(), [&](const auto& g) { return g.first == name; });
  if (it == r.gains.end()) throw std::runtime_error("no gain " + name);
  return it->second;
}

}  // namespace

TEST(PluginContext, AFiveStateModelCrossesAbi21WithItsNamesAndShapes) {
  const ControllerContext ctx = context_with_states(5);
  const ControllerPtr c = configured(TRUE_STATE_DECLARED_PLUGIN, ctx);
  const DesignReport r = c->design_report();
  // The plugin echoes what its ControllerContext held: the same 5x5 A (row-major both ways) and 2x5 outputs.
  EXPECT_EQ(gain(r, "context_A"), ctx.plant.A);
  EXPECT_EQ(gain(r, "context_output_matrix"), ctx.output_matrix);
  ASSERT_TRUE(r.details.IsMap());
  ASSERT_EQ(r.details["state_names"].size(), 5u);
  EXPECT_EQ(r.details["state_names"][4].as<std::string>(), "s4");
}

TEST(PluginContext, TheFourStateModelReachesNewAndOldPluginsAlike) {
  const ControllerContext ctx = context_with_states(4);
  const DesignReport r = configured(TRUE_STATE_DECLARED_PLUGIN, ctx)->design_report();
  EXPECT_EQ(gain(r, "context_A"), ctx.plant.A);
  EXPECT_EQ(r.details["state_names"][2].as<std::string>(), "theta");
  // A 2.0 table (no capabilities field: the garbage past its struct_size is not read) configures on 4 states.
  const ControllerFactory old = host::load_plugin(OLD_MINOR_PLUGIN);
  EXPECT_FALSE(old.capabilities.reads_true_state);
  EXPECT_NO_THROW(configured(OLD_MINOR_PLUGIN, ctx));
}

TEST(PluginContext, AnAbi20PluginIsRefusedAnotherSizeInOneLine) {
  try {
    configured(OLD_MINOR_PLUGIN, context_with_states(6));
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("plugin ABI 2.0"), std::string::npos) << m;
    EXPECT_NE(m.find("has 6 states"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST(PluginContext, AFourStatePluginOfAbi21ChecksTheSizeItself) {
  // The C example (ABI 2.1) reads num_states and refuses a model that is not the cart-pole's.
  try {
    configured(C_PLUGIN, context_with_states(5));
    FAIL() << "expected a design error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("needs the 4-state cart-pole design model, this one has 5 states"),
              std::string::npos)
        << e.what();
  }
}

TEST(PluginContext, CapabilitiesAreReadFromTheTable) {
  EXPECT_TRUE(host::load_plugin(TRUE_STATE_DECLARED_PLUGIN).capabilities.reads_true_state);
  EXPECT_FALSE(host::load_plugin(TRUE_STATE_UNDECLARED_PLUGIN).capabilities.reads_true_state);
  EXPECT_FALSE(host::load_plugin(C_PLUGIN).capabilities.reads_true_state);
  EXPECT_TRUE(configured(TRUE_STATE_DECLARED_PLUGIN, context_with_states(4))->reads_true_state());
}

// ABI 2.2: the chain between controller and plant crosses the boundary (the SDK's to_context reads it back), and a
// design report's compensates_delays key reaches the host.
TEST(PluginContext, TheSignalChainCrossesAbi22) {
  ControllerContext ctx = context_with_states(4);
  ctx.input_delay_s = 0.02;
  ctx.input_delay_max_s = 0.035;
  ctx.computation_delay = true;
  ctx.measurement_delay_s = {0.003, 0.007};
  ctx.resolution = {0.0001, 2.0 * M_PI / 4096.0};
  const ControllerPtr c = configured(TRUE_STATE_DECLARED_PLUGIN, ctx);
  const DesignReport r = c->design_report();
  const Eigen::MatrixXd& chain = gain(r, "context_chain");
  ASSERT_EQ(chain.cols(), 7);
  EXPECT_EQ(chain(0, 0), 0.02);
  EXPECT_EQ(chain(0, 1), 0.035);
  EXPECT_EQ(chain(0, 2), 1.0);
  EXPECT_EQ(chain(0, 3), 0.003);
  EXPECT_EQ(chain(0, 4), 0.007);
  EXPECT_EQ(chain(0, 5), 0.0001);
  EXPECT_EQ(chain(0, 6), 2.0 * M_PI / 4096.0);
  EXPECT_FALSE(r.compensates_delays);
  // A plugin whose report declares compensation: the host reads the key.
  const ControllerFactory f = host::load_plugin(TRUE_STATE_DECLARED_PLUGIN);
  ControllerPtr d = f.create();
  auto defaults_source = std::make_shared<ConfigSource>();
  defaults_source->file = f.default_source;
  ConfigBlock block(YAML::Load("{compensates_delays: true}"), std::make_shared<ConfigSource>(), "controllers." + f.name,
                    load_yaml_string(f.default_yaml, f.default_source), defaults_source);
  d->configure(block, ctx);
  EXPECT_TRUE(d->design_report().compensates_delays);
  // An ABI 2.0 plugin still configures with the longer context (it reads only its own fields).
  EXPECT_NO_THROW(configured(OLD_MINOR_PLUGIN, ctx));
}
