// Writes small ONNX models as seeds for fuzz_onnx (bench/fuzz/seed runs it): the shared checkpoints
// are 160 kB of weights, which makes every mutation slow and mostly lands in float data. These keep
// what the harness reads (graph inputs and outputs with their dims, initializers, metadata_props)
// with a handful of weights.
#include <onnx/onnx_pb.h>

#include <cstdio>
#include <fstream>
#include <string>

namespace {

void io(onnx::ValueInfoProto* v, const std::string& name, const std::string& batch, long long width) {
  v->set_name(name);
  auto* t = v->mutable_type()->mutable_tensor_type();
  t->set_elem_type(onnx::TensorProto::FLOAT);
  auto* b = t->mutable_shape()->add_dim();
  if (batch.empty()) b->set_dim_value(1);
  else b->set_dim_param(batch);
  t->mutable_shape()->add_dim()->set_dim_value(width);
}

onnx::ModelProto gemm(int in, int out, const std::string& batch) {
  onnx::ModelProto m;
  m.set_ir_version(7);
  m.set_producer_name("gecco-bench fuzz seed");
  m.add_opset_import()->set_version(11);
  auto* g = m.mutable_graph();
  g->set_name("seed");
  io(g->add_input(), "obs", batch, in);
  io(g->add_output(), "actions", batch, out);
  auto* w = g->add_initializer();
  w->set_name("w");
  w->set_data_type(onnx::TensorProto::FLOAT);
  w->add_dims(out);
  w->add_dims(in);
  for (int i = 0; i < in * out; ++i) w->add_float_data(0.01f * static_cast<float>(i % 5));
  auto* n = g->add_node();
  n->set_op_type("Gemm");
  n->add_input("obs");
  n->add_input("w");
  n->add_output("actions");
  auto* a = n->add_attribute();
  a->set_name("transB");
  a->set_type(onnx::AttributeProto::INT);
  a->set_i(1);
  return m;
}

void meta(onnx::ModelProto& m, const std::string& k, const std::string& v) {
  auto* p = m.add_metadata_props();
  p->set_key(k);
  p->set_value(v);
}

void save(const onnx::ModelProto& m, const std::string& file) {
  std::ofstream out(file, std::ios::binary);
  if (!m.SerializeToOstream(&out)) {
    std::fprintf(stderr, "cannot write %s\n", file.c_str());
    std::exit(1);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <output folder>\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  save(gemm(3, 2, ""), dir + "/fixed_batch.onnx");
  save(gemm(3, 2, "batch"), dir + "/dynamic_batch.onnx");
  onnx::ModelProto m = gemm(4, 2, "batch");
  meta(m, "joint_names", "LF_HAA,RF_HAA");
  meta(m, "default_joint_pos", "0.000,0.400");
  meta(m, "action_scale", "0.5");
  meta(m, "joint_stiffness", "[80.0, 80.0]");
  meta(m, "joint_damping", "2.0,2.0");
  meta(m, "observation_names", "base_lin_vel,joint_pos");
  meta(m, "command_names", "");
  meta(m, "run_path", "seed/run");
  save(m, dir + "/metadata.onnx");
  onnx::ModelProto r = gemm(3, 2, "");
  io(r.mutable_graph()->add_input(), "h_in", "", 8);
  save(r, dir + "/recurrent.onnx");
  return 0;
}
