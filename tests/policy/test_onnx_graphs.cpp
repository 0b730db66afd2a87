// OnnxPolicy on hand-built graphs (written with libonnx's protobuf classes, no shared data): the
// batching probe's fall-back to row-by-row, the refusal of a graph with a second (recurrent state)
// input, and act() given a wrong column count.
#include <gtest/gtest.h>
#include <onnx/onnx_pb.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gecco/core/error.hpp"
#include "gecco/policy/onnx_policy.hpp"
#include "policy_test_support.hpp"
#include "support/errors.hpp"

using namespace gecco;
namespace gp = gecco::policy;

namespace {

void addIo(onnx::ValueInfoProto* v, const std::string& name, long long width) {
  v->set_name(name);
  auto* t = v->mutable_type()->mutable_tensor_type();
  t->set_elem_type(onnx::TensorProto::FLOAT);
  t->mutable_shape()->add_dim()->set_dim_param("batch");
  t->mutable_shape()->add_dim()->set_dim_value(width);
}

onnx::ModelProto emptyModel() {
  onnx::ModelProto model;
  model.set_ir_version(7);
  model.set_producer_name("gecco-bench tests");
  auto* op = model.add_opset_import();
  op->set_domain("");
  op->set_version(11);
  model.mutable_graph()->set_name("g");
  return model;
}

void save(const onnx::ModelProto& model, const std::filesystem::path& file) {
  std::ofstream out(file, std::ios::binary);
  ASSERT_TRUE(model.SerializeToOstream(&out));
}

// y = Reshape(Transpose(x), [-1, n]): the identity for one row, but a batch of two interleaves the
// rows' values (row 0 becomes x0[0], x1[0], x0[1], x1[1], ...). A graph that declares a dynamic
// batch yet mixes rows like this is what the probe exists to catch.
onnx::ModelProto rowMixingModel(int n, bool fixed_rows = false) {
  onnx::ModelProto model = emptyModel();
  onnx::GraphProto* g = model.mutable_graph();
  addIo(g->add_input(), "obs", n);
  addIo(g->add_output(), "actions", n);
  onnx::TensorProto* shape = g->add_initializer();
  shape->set_name("shape");
  shape->set_data_type(onnx::TensorProto::INT64);
  shape->add_dims(2);
  shape->add_int64_data(fixed_rows ? 1 : -1);  // [1, n]: a batch of two cannot be reshaped at all
  shape->add_int64_data(n);
  onnx::NodeProto* t = g->add_node();
  t->set_op_type("Transpose");
  t->set_name("t");
  t->add_input("obs");
  t->add_output("xt");
  onnx::AttributeProto* perm = t->add_attribute();
  perm->set_name("perm");
  perm->set_type(onnx::AttributeProto::INTS);
  perm->add_ints(1);
  perm->add_ints(0);
  onnx::NodeProto* r = g->add_node();
  r->set_op_type("Reshape");
  r->set_name("r");
  r->add_input("xt");
  r->add_input("shape");
  r->add_output("actions");
  return model;
}

}  // namespace

TEST(OnnxProbe, ADynamicBatchThatMixesRowsFallsBackToRowByRowAndStaysCorrect) {
  const auto file = gp::testing::outDir() / "row_mixing.onnx";
  save(rowMixingModel(4), file);
  auto p = gp::OnnxPolicy::load(file, 4, 4);
  EXPECT_FALSE(p->batched());
  EXPECT_EQ(p->maxBatch(), 1);
  // Row by row the graph is the identity, so each action row is its observation row (in float).
  MatX obs(3, 4), act;
  obs << 0.5, -1.25, 2.0, 0.75,  //
      -0.5, 3.0, 0.25, -2.0,     //
      1.0, 1.5, -0.125, 4.0;
  p->act(obs, act);
  ASSERT_EQ(act.rows(), 3);
  ASSERT_EQ(act.cols(), 4);
  EXPECT_EQ(act, obs);
}

TEST(OnnxProbe, ADynamicBatchThatFailsOnTwoRowsFallsBackToRowByRow) {
  const auto file = gp::testing::outDir() / "one_row_reshape.onnx";
  save(rowMixingModel(3, true), file);
  auto p = gp::OnnxPolicy::load(file, 3, 3);
  EXPECT_FALSE(p->batched());
  MatX obs(2, 3), act;
  obs << 1.5, -2.0, 0.25,  //
      -0.75, 3.0, 8.0;
  p->act(obs, act);
  EXPECT_EQ(act, obs);
}

TEST(OnnxProbe, ADynamicBatchThatReproducesSingleRowsIsBatched) {
  // The same probe's other outcome, so the test above cannot pass by the probe never batching.
  const auto file = gp::testing::outDir() / "plain_mlp.onnx";
  gp::testing::writeOnnx(gp::testing::randomMlp({4, 8, 4}, false, 5), file, 11, 0);
  auto p = gp::OnnxPolicy::load(file, 4, 4);
  EXPECT_TRUE(p->batched());
  EXPECT_GT(p->maxBatch(), 1);
}

TEST(OnnxProbe, AGraphWithASecondInputIsRefusedAsRecurrent) {
  onnx::ModelProto model = emptyModel();
  onnx::GraphProto* g = model.mutable_graph();
  addIo(g->add_input(), "obs", 4);
  addIo(g->add_input(), "h_in", 4);
  addIo(g->add_output(), "actions", 4);
  onnx::NodeProto* n = g->add_node();
  n->set_op_type("Add");
  n->set_name("add");
  n->add_input("obs");
  n->add_input("h_in");
  n->add_output("actions");
  const auto file = gp::testing::outDir() / "two_inputs.onnx";
  save(model, file);
  const std::string msg = test::errorOf([&] { gp::OnnxPolicy::load(file, 4, 4); });
  EXPECT_NE(msg.find("two_inputs.onnx"), std::string::npos) << msg;
  EXPECT_NE(msg.find("further inputs (h_in)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("recurrent ONNX policies are not supported"), std::string::npos) << msg;
}

TEST(OnnxProbe, ActGivenAWrongColumnCountSaysBothNumbers) {
  const auto file = gp::testing::outDir() / "ten_in.onnx";
  gp::testing::writeOnnx(gp::testing::randomMlp({10, 8, 3}, false, 9), file, 11, 0);
  auto p = gp::OnnxPolicy::load(file, 10, 3);
  MatX obs = MatX::Zero(2, 7), act;
  const std::string msg = test::errorOf([&] { p->act(obs, act); });
  EXPECT_NE(msg.find("ten_in.onnx"), std::string::npos) << msg;
  EXPECT_NE(msg.find("act() given 7 observation values per row, the network takes 10"), std::string::npos)
      << msg;
}
