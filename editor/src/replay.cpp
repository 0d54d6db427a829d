#include "cubist/editor/replay.h"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cubist/engine/error.h"
#include "cubist/engine/versioned_json.h"

namespace cubist::editor {
namespace {

using Json = nlohmann::json;

[[noreturn]] void fail(const std::string& source, const std::string& message) {
  throw InputError(source + ": " + message);
}

const char* waitName(ReplayWait wait) {
  switch (wait) {
    case ReplayWait::None: return "none";
    case ReplayWait::Segmentation: return "segmentation";
    case ReplayWait::Bake: return "bake";
    case ReplayWait::Idle: return "idle";
  }
  return "none";
}

ReplayFrame parseFrame(const Json& f, std::size_t index, const runtime::AppInput& previous, const std::string& source) {
  const std::string label = "frame " + std::to_string(index);
  if (!f.is_object()) fail(source, label + " must be a JSON object, got " + f.dump());
  ReplayFrame frame;
  frame.input.mouseX = previous.mouseX;
  frame.input.mouseY = previous.mouseY;
  frame.input.buttons = previous.buttons;
  for (const auto& [key, value] : f.items()) {
    if (key == "mouse") {
      if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number())
        fail(source, label + " field 'mouse' must be [x, y] in window pixels, got " + value.dump());
      frame.input.mouseX = value[0].get<double>();
      frame.input.mouseY = value[1].get<double>();
    } else if (key == "buttons") {
      if (!value.is_array()) fail(source, label + " field 'buttons' must be a list of \"left\", \"right\", \"middle\"");
      frame.input.buttons = {false, false, false};
      for (const Json& b : value) {
        const std::string name = b.is_string() ? b.get<std::string>() : "";
        if (name == "left") frame.input.buttons[0] = true;
        else if (name == "right") frame.input.buttons[1] = true;
        else if (name == "middle") frame.input.buttons[2] = true;
        else fail(source, label + " field 'buttons' has " + b.dump() + "; use \"left\", \"right\" or \"middle\"");
      }
    } else if (key == "keys") {
      if (!value.is_array()) fail(source, label + " field 'keys' must be a list of key names");
      for (const Json& k : value) {
        if (!k.is_string()) fail(source, label + " field 'keys' must hold strings, got " + k.dump());
        frame.input.keysPressed.push_back(k.get<std::string>());
      }
    } else if (key == "ctrl" || key == "shift") {
      if (!value.is_boolean()) fail(source, label + " field '" + key + "' must be true or false");
      (key == "ctrl" ? frame.input.ctrl : frame.input.shift) = value.get<bool>();
    } else if (key == "wheel") {
      if (!value.is_number()) fail(source, label + " field 'wheel' must be a number of scroll steps");
      frame.input.wheel = value.get<double>();
    } else if (key == "screenshot") {
      if (!value.is_string() || value.get<std::string>().empty())
        fail(source, label + " field 'screenshot' must be a file name");
      frame.screenshot = value.get<std::string>();
    } else if (key == "wait") {
      const std::string name = value.is_string() ? value.get<std::string>() : "";
      if (name == "segmentation") frame.wait = ReplayWait::Segmentation;
      else if (name == "bake") frame.wait = ReplayWait::Bake;
      else if (name == "idle") frame.wait = ReplayWait::Idle;
      else fail(source, label + " field 'wait' must be \"segmentation\", \"bake\" or \"idle\", got " + value.dump());
    } else if (key == "repeat") {
      if (!value.is_number_integer() || value.get<int>() < 1)
        fail(source, label + " field 'repeat' must be a whole number of frames, at least 1");
      frame.repeat = value.get<int>();
    } else {
      fail(source, label + " has an unknown field '" + key + "'");
    }
  }
  return frame;
}

}  // namespace

Replay parseReplay(std::string_view text, const std::string& source) {
  const Json root = parseVersionedJson(text, source, "cubist-editor-replay", kReplayFormatVersion, "replay");
  Replay replay;
  if (const auto it = root.find("window"); it != root.end()) {
    if (!it->is_array() || it->size() != 2 || !(*it)[0].is_number_integer() || !(*it)[1].is_number_integer() ||
        (*it)[0].get<int>() < kReplayMinimumSize || (*it)[1].get<int>() < kReplayMinimumSize)
      fail(source, "field 'window' must be [width, height] in pixels, each at least " +
                       std::to_string(kReplayMinimumSize));
    replay.width = (*it)[0].get<int>();
    replay.height = (*it)[1].get<int>();
  }
  const auto frames = root.find("frames");
  if (frames == root.end() || !frames->is_array()) fail(source, "field 'frames' must be a list of frames");
  runtime::AppInput previous;
  for (std::size_t i = 0; i < frames->size(); ++i) {
    replay.frames.push_back(parseFrame((*frames)[i], i, previous, source));
    previous = replay.frames.back().input;
  }
  return replay;
}

Replay readReplay(const std::filesystem::path& path) {
  return parseReplay(readTextFile(path, "cannot be read"), path.string());
}

std::string Replay::json() const {
  Json root;
  root["format"] = "cubist-editor-replay";
  root["version"] = kReplayFormatVersion;
  root["window"] = {width, height};
  root["frames"] = Json::array();
  for (const ReplayFrame& frame : frames) {
    Json f;
    f["mouse"] = {frame.input.mouseX, frame.input.mouseY};
    Json buttons = Json::array();
    const char* names[3] = {"left", "right", "middle"};
    for (int b = 0; b < 3; ++b)
      if (frame.input.buttons[std::size_t(b)]) buttons.push_back(names[b]);
    f["buttons"] = buttons;
    if (!frame.input.keysPressed.empty()) f["keys"] = frame.input.keysPressed;
    if (frame.input.ctrl) f["ctrl"] = true;
    if (frame.input.shift) f["shift"] = true;
    if (frame.input.wheel != 0.0) f["wheel"] = frame.input.wheel;
    if (frame.screenshot) f["screenshot"] = *frame.screenshot;
    if (frame.wait != ReplayWait::None) f["wait"] = waitName(frame.wait);
    if (frame.repeat != 1) f["repeat"] = frame.repeat;
    root["frames"].push_back(f);
  }
  return root.dump(1) + "\n";
}

runtime::AppInput ReplayPlayer::next(bool segmenting, bool baking, std::optional<std::string>& screenshot) {
  screenshot.reset();
  if (finished()) return held_;
  const ReplayFrame& frame = replay_.frames[entry_];
  if (repeated_ == 0) {
    const bool waiting = (frame.wait == ReplayWait::Segmentation && segmenting) ||
                         (frame.wait == ReplayWait::Bake && baking) ||
                         (frame.wait == ReplayWait::Idle && (segmenting || baking));
    if (waiting) {
      runtime::AppInput hold = held_;
      hold.keysPressed.clear();
      hold.wheel = 0.0;
      return hold;
    }
  }
  runtime::AppInput input = frame.input;
  if (repeated_ > 0) {
    input.keysPressed.clear();
    input.wheel = 0.0;
  }
  if (++repeated_ >= frame.repeat) {
    screenshot = frame.screenshot;
    repeated_ = 0;
    ++entry_;
  }
  held_ = input;
  return input;
}

}  // namespace cubist::editor
