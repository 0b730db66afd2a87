#pragma once
// What an ONNX checkpoint says about itself in its `metadata_props` (string key -> string value), as
// mjlab's exporter writes them: lists as comma-separated text ("LF_HAA,LF_HFE,...", "0.000,0.400"),
// single numbers as text. The checkpoint then carries its own joint order, default pose, action
// scale and drive gains, so a policy file may leave them out; where both say something they must
// agree (loadPolicy refuses otherwise, with one message naming both values).
//
// Keys read (all optional; any other key is kept as raw text and shown, never interpreted):
//   joint_names        checkpoint joint order of every joint vector in and out
//   default_joint_pos  the default pose (checkpoint order) joint_pos_rel and the action offset use
//   action_scale       one number for every joint, or one per joint (checkpoint order)
//   joint_stiffness    drive kp per joint (N m/rad): MuJoCo position actuators, integrated implicitly
//   joint_damping      drive kd per joint (N m s/rad)
//   observation_names, command_names, run_path: shown (policy info, policy contract), not enforced,
//   since trainers name the same term differently (mjlab's "joint_pos" is the layout's joint_pos_rel).
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gecco::policy {

/// A number as the metadata wrote it: its text says how precisely (mjlab rounds to 3 decimals by
/// default, newer exporters write full precision).
struct MetadataNumber {
  double value = 0.0;
  std::string text;   ///< the token as written ("0.400")
  int decimals = 0;   ///< digits after the decimal point in `text` (0 for "300" or "3e2")
  /// Whether `v` rounds to this number at the precision it was written: |v - value| within half a
  /// unit of its last decimal (plus a relative 1e-12 for exactly written values).
  bool agrees(double v) const;
};

struct CheckpointMetadata {
  std::filesystem::path file;                               ///< the checkpoint it came from
  std::vector<std::pair<std::string, std::string>> props;   ///< every entry, in file order
  std::vector<std::string> joint_names;                     ///< empty: not given
  std::vector<MetadataNumber> default_joint_pos;            ///< empty: not given
  std::vector<MetadataNumber> action_scale;
  std::vector<MetadataNumber> joint_stiffness;
  std::vector<MetadataNumber> joint_damping;
  std::vector<std::string> observation_names, command_names;
  std::string run_path;

  bool empty() const { return props.empty(); }
  /// The raw text of `key`, or nullptr.
  const std::string* raw(const std::string& key) const;
};

/// The metadata keys this harness interprets (the list above).
const std::vector<std::string>& interpretedMetadataKeys();

/// Parses the entries of `file`'s metadata_props. A key given twice, a list with an empty or
/// non-numeric entry, a non-finite number, or lists whose lengths disagree with joint_names:
/// gecco::Error "FILE: ONNX metadata 'KEY': problem (value 'TEXT')".
CheckpointMetadata parseCheckpointMetadata(const std::filesystem::path& file,
                                           std::vector<std::pair<std::string, std::string>> props);

/// Reads and parses an ONNX file's metadata_props with the ONNX protobuf (no network is built).
CheckpointMetadata readCheckpointMetadata(const std::filesystem::path& onnx_file);

/// "0.5" or "[0.000, 0.400, ...]" as written.
std::string metadataText(const std::vector<MetadataNumber>& v);

}  // namespace gecco::policy
