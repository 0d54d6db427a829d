#pragma once
// Replay files (docs/editor-replay-format.md): the editor's input frame by frame, so that a
// session runs again unattended (tests under Xvfb, bug reports) and draws what it drew.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cubist/runtime/app_window.h"

namespace cubist::editor {

inline constexpr int kReplayFormatVersion = 1;
inline constexpr int kReplayMinimumSize = 64;

// What a frame waits for before it takes its input: the editor draws frames (with the input
// held as it was, no keys) until that work is done.
enum class ReplayWait { None, Segmentation, Bake, Idle };

struct ReplayFrame {
  runtime::AppInput input;  // mouse and buttons as held; keys pressed this frame
  ReplayWait wait = ReplayWait::None;
  std::optional<std::string> screenshot;  // a PNG of this frame, relative to the output folder
  int repeat = 1;  // the frame's input this many frames (keys and wheel on the first only)
};

struct Replay {
  int width = 1280, height = 720;
  std::vector<ReplayFrame> frames;
  // The file's text form: what parseReplay reads back.
  std::string json() const;
};

// Throws InputError naming the file, the frame and the field.
Replay parseReplay(std::string_view text, const std::string& sourceName);
Replay readReplay(const std::filesystem::path& path);

// Hands out a replay's frames one at a time, holding one while its wait lasts.
class ReplayPlayer {
public:
  explicit ReplayPlayer(Replay replay) : replay_(std::move(replay)) {}
  bool finished() const { return entry_ >= replay_.frames.size(); }
  // The next frame's input; `segmenting` and `baking` say what is running. `screenshot`
  // receives the name of the frame's picture, if it has one.
  runtime::AppInput next(bool segmenting, bool baking, std::optional<std::string>& screenshot);
  std::size_t entry() const { return entry_; }

private:
  Replay replay_;
  std::size_t entry_ = 0;
  int repeated_ = 0;
  runtime::AppInput held_;  // the last input, held while waiting
};

}  // namespace cubist::editor
