#pragma once
// Actuator models: joint targets -> joint torques, evaluated every physics step (200 Hz) by
// sim::World, which hands the torques to the engine for that step (Bullet's own joint motors are
// never used: they are stiff velocity servos, not PD laws). The one exception is the implicit drive
// (ImplicitPdActuator), which has no torque to compute before the step: the engine solves it.
//
// Every vector here is in the robot's POLICY joint order (robot.yaml `joint_order`). compute() must
// not allocate: it runs 200 times per simulated second for every joint of every environment.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "gecco/core/types.hpp"
#include "gecco/robot/config.hpp"

namespace gecco::sim {

/// A PD drive that the physics step solves itself rather than a torque computed beforehand: per
/// joint tau = kp (q_des - q) - kd qd, clipped to +-effort_limit, solved with the contacts inside the
/// engine's step. Each engine discretises it its own way, and docs/joint_dynamics.md gives each law:
/// Bullet's joint rows reproduce the continuous law's two modes exactly over a step (deliberately not
/// PhysX's implicit Euler, which settles 8-11 % slower at ANYmal's gains); MuJoCo's servo is explicit
/// under its Euler integrator and damping-implicit under `implicit`.
struct ImplicitDrive {
  double kp = 0.0;            ///< N m / rad
  double kd = 0.0;            ///< N m s / rad
  double effort_limit = 0.0;  ///< N m, every joint; with per-joint limits, the largest of them
  VecX effort_limits;         ///< N m per joint (policy order); empty: effort_limit for every joint
  /// Joint i's limit.
  double limit(int i) const { return effort_limits.size() > 0 ? effort_limits[i] : effort_limit; }
};

/// The actuator models, by robot.yaml's `type`.
enum class ActuatorKind { Pd, DcMotor, Lstm, ImplicitPd };
/// "pd", "dc_motor", "lstm" or "implicit_pd".
const char* actuatorKindName(ActuatorKind kind);

/// What an actuator model is, as data: its kind and every parameter it runs with (the fields its
/// kind does not have stay at their defaults). Actuator::describe() is its one text form, and what
/// reads an actuator's provenance (the policy contract) reads these fields, not that text.
struct ActuatorInfo {
  ActuatorKind kind = ActuatorKind::Pd;
  double kp = 0.0;                 ///< N m / rad (pd, dc_motor, implicit_pd)
  double kd = 0.0;                 ///< N m s / rad (pd, dc_motor, implicit_pd)
  double effort_limit = 0.0;       ///< N m, every joint; with per-joint limits, the largest of them
  /// N m per joint (policy order) when they differ; empty: effort_limit for every joint. Alike
  /// limits are always the scalar form, so that one limit describes itself as "effort_limit=80".
  VecX effort_limits;
  double saturation_effort = 0.0;  ///< N m (dc_motor, lstm)
  double velocity_limit = 0.0;     ///< rad/s (dc_motor, lstm)
  std::string network;             ///< lstm: the network file, as it was loaded
  std::size_t layers = 0;          ///< lstm
  int hidden = 0;                  ///< lstm
  Vec2 in_scale = Vec2::Ones();    ///< lstm: on (q_des - q, qd)
  double out_scale = 1.0;          ///< lstm
};

/// How describeActuator names a network file: as loaded, or by its file name alone (a results
/// header is compared across checkouts, shards and resumes: it must not say where one lives).
enum class NetworkPath { AsLoaded, FileName };
/// One line naming the model and every parameter, e.g. "pd kp=80 kd=2 effort_limit=80", per-joint
/// limits as "effort_limit=[23.7 23.7 45.43 ...]" (policy order). Results headers carry these lines
/// and resume and merge compare them: the format never changes.
std::string describeActuator(const ActuatorInfo& info, NetworkPath path = NetworkPath::AsLoaded);

class Actuator {
 public:
  virtual ~Actuator() = default;
  /// Clears internal state (the LSTM's hidden and cell states); called on every robot reset.
  virtual void reset() {}
  /// Joint torques `tau` (resized by the caller to num_joints) from the position targets `q_des`,
  /// the joint positions `q` and velocities `qd`. Position targets only: the velocity target is 0.
  virtual void compute(const VecX& q_des, const VecX& q, const VecX& qd, VecX& tau) = 0;
  /// The model and its parameters.
  virtual ActuatorInfo info() const = 0;
  /// describeActuator(info()): one line naming the model and every parameter, for result files.
  std::string describe() const { return describeActuator(info()); }
  virtual int numJoints() const = 0;
  /// The same model with the same parameters in its reset state: what a new World needs, without
  /// reading the network file again (one prototype per suite, a clone per trial).
  virtual std::unique_ptr<Actuator> clone() const = 0;
  /// Non-null for a drive that the World solves inside the physics step (compute() is then not
  /// called: there is no torque to compute before the step).
  virtual const ImplicitDrive* implicitDrive() const { return nullptr; }
};

/// The implicit PD drive (robot.yaml `type: implicit_pd`): the drive of IsaacLab's ImplicitActuator,
/// mjlab's and MuJoCo Warp's position actuators. sim::World solves it with the contacts.
class ImplicitPdActuator final : public Actuator {
 public:
  ImplicitPdActuator(int num_joints, double kp, double kd, double effort_limit);
  /// Per-joint limits (policy order, one per joint).
  ImplicitPdActuator(int num_joints, double kp, double kd, const VecX& effort_limits);
  void compute(const VecX& q_des, const VecX& q, const VecX& qd, VecX& tau) override;
  ActuatorInfo info() const override;
  int numJoints() const override { return n_; }
  std::unique_ptr<Actuator> clone() const override { return std::make_unique<ImplicitPdActuator>(*this); }
  const ImplicitDrive* implicitDrive() const override { return &drive_; }

 private:
  int n_;
  ImplicitDrive drive_;
};

/// IsaacLab's DC-motor torque-speed clip (actuator_pd.py, DCMotor._clip_effort): the torque is
/// bounded above by sat*(1 - qd/v_lim) clipped to [0, effort_limit] and below by
/// sat*(-1 - qd/v_lim) clipped to [-effort_limit, 0]. Clipping each bound at 0 matters: without it a
/// joint turning faster than v_lim would get up to effort_limit of braking torque it did not ask for.
double dcMotorClip(double tau, double qd, double saturation_effort, double effort_limit,
                   double velocity_limit);

/// Ideal PD: tau = kp (q_des - q) - kd qd, clipped to +-effort_limit.
class PdActuator final : public Actuator {
 public:
  PdActuator(int num_joints, double kp, double kd, double effort_limit);
  /// Per-joint limits (policy order, one per joint).
  PdActuator(int num_joints, double kp, double kd, const VecX& effort_limits);
  void compute(const VecX& q_des, const VecX& q, const VecX& qd, VecX& tau) override;
  ActuatorInfo info() const override;
  int numJoints() const override { return n_; }
  std::unique_ptr<Actuator> clone() const override { return std::make_unique<PdActuator>(*this); }

 private:
  int n_;
  double kp_, kd_;
  VecX effort_;  // per joint
};

/// IsaacLab's DCMotor: the PD law of PdActuator, then dcMotorClip.
class DcMotorActuator final : public Actuator {
 public:
  DcMotorActuator(int num_joints, double kp, double kd, double saturation_effort, double effort_limit,
                  double velocity_limit);
  /// Per-joint limits (policy order, one per joint).
  DcMotorActuator(int num_joints, double kp, double kd, double saturation_effort, const VecX& effort_limits,
                  double velocity_limit);
  void compute(const VecX& q_des, const VecX& q, const VecX& qd, VecX& tau) override;
  ActuatorInfo info() const override;
  int numJoints() const override { return n_; }
  std::unique_ptr<Actuator> clone() const override { return std::make_unique<DcMotorActuator>(*this); }

 private:
  int n_;
  double kp_, kd_, sat_;
  VecX effort_;  // per joint
  double vlim_;
};

/// Weights of a stacked single-direction LSTM followed by Linear(hidden -> 1), as read from ONNX.
/// Gate blocks are stored in ONNX's order (i, o, f, c), each `hidden` rows.
struct LstmWeights {
  int hidden = 0;
  int input = 0;
  struct Layer {
    MatX W;   ///< (4 hidden) x in
    MatX R;   ///< (4 hidden) x hidden
    VecX b;   ///< 4 hidden: Wb + Rb summed
  };
  std::vector<Layer> layers;
  VecX head_w;            ///< hidden
  double head_b = 0.0;
  Vec2 in_scale = Vec2::Ones();  ///< multiplies (q_des - q, qd) before the first layer
  double out_scale = 1.0;        ///< multiplies the Linear output
  bool has_in_scale = false;     ///< the graph carries in_scale (else the config's scales apply)
  bool has_out_scale = false;    ///< the graph carries out_scale
};

/// Reads an actuator network exported as Mul(in_scale) -> LSTM -> ... -> LSTM -> MatMul + Add ->
/// Mul(out_scale), the layout of ../shared/actuators/anydrive_v3_lstm/anydrive_v3_lstm.onnx.
/// Throws gecco::Error naming the file when it is missing, does not parse, or has another layout.
LstmWeights loadLstmOnnx(const std::filesystem::path& onnx_file);

/// IsaacLab's ActuatorNetLSTM: each joint runs through the same network independently with its own
/// (h, c) state; input (q_des - q, qd) scaled by in_scale, output times out_scale, then the DC-motor
/// torque-speed clip. The state is zeroed by reset().
class LstmActuator final : public Actuator {
 public:
  /// The float32 kernel: 4-wide SSE2 vectors, 8-wide AVX2 or 16-wide AVX-512F ones where the CPU
  /// has them. Fastest takes the widest the CPU has, Avx2 at most AVX2. All give the same bits (no
  /// FMA, the same operations in the same order per joint).
  enum class Kernel { Fastest, Avx2, Sse2 };
  LstmActuator(int num_joints, LstmWeights weights, double saturation_effort, double effort_limit,
               double velocity_limit, std::string source = {}, Kernel kernel = Kernel::Fastest);
  /// Per-joint limits (policy order, one per joint).
  LstmActuator(int num_joints, LstmWeights weights, double saturation_effort, const VecX& effort_limits,
               double velocity_limit, std::string source = {}, Kernel kernel = Kernel::Fastest);
  void reset() override;
  void compute(const VecX& q_des, const VecX& q, const VecX& qd, VecX& tau) override;
  ActuatorInfo info() const override;
  int numJoints() const override { return n_; }
  std::unique_ptr<Actuator> clone() const override;
  /// The network torque before the DC clip, for tests.
  const VecX& rawTorque() const { return raw_; }
  /// "avx512", "avx2" or "sse2": the kernel in use.
  const char* kernelName() const { return width_ == 16 ? "avx512" : width_ == 8 ? "avx2" : "sse2"; }

 private:
  int n_;
  LstmWeights w_;
  double sat_;
  VecX effort_;  // per joint
  double vlim_;
  std::string source_;
  int width_ = 4;  // floats per vector of the kernel in use
  // Evaluated in float32, as the network was trained and exported (the reference torques are
  // float32 PyTorch's). Structure of arrays: every buffer is row-major with one row per network
  // quantity and one float per joint along the row, padded to lanes_ (whole vectors of the kernel),
  // so every gate product is one weight times a contiguous row of joints (src/sim/lstm_kernel.inc).
  struct LayerF {
    int row0 = 0;            // first row of xh_ this layer reads: its input, then its own h
    int cols = 0;            // input + hidden
    // [W R] fused, (4 hidden) x cols row-major, and the bias, pre-scaled for the gate functions.
    std::vector<float> wr;
    std::vector<float> b;
  };
  struct NetworkF {
    std::vector<LayerF> layers;
    std::vector<float> head_w;
  };
  // Shared by the clones (one per World): a runner thread steps a batch of Worlds in turn, and one
  // copy of the weights stays in cache where one per World would not.
  std::shared_ptr<const NetworkF> net_f_;
  int lanes_ = 0;
  std::vector<float> xh_;     // rows: network input (2), then every layer's h (hidden each)
  std::vector<float> c_;      // every layer's cell state, hidden rows each
  std::vector<float> gates_;  // 4 hidden rows, scratch
  std::vector<float> out_;    // 1 row: the Linear head's dot product, scratch
  std::vector<char> poisoned_;  // per joint: had a non-finite input since reset(), torque NaN
  VecX raw_;
};

/// The model robot.yaml asks for ("pd", "dc_motor", "lstm" or "implicit_pd"), with its per-joint effort
/// limits when it has them. A relative `network` path is resolved through gecco::findProjectFile.
/// Throws gecco::Error for an unknown type, a bad file, or per-joint limits for another joint count.
std::unique_ptr<Actuator> makeActuator(const robot::ActuatorConfig& config, int num_joints);

}  // namespace gecco::sim
