#include "runtime_test_support.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include "cubist/engine/polycube.h"

namespace cubist::test {

namespace {

Asset assetFromPolycube(const char* json, const char* name) {
  Polycube polycube = parsePolycube(json, name);
  PolycubeSurface surface = buildPolycubeSurface(polycube, name);
  Asset asset;
  for (const glm::dvec3& p : surface.mesh.positions) asset.base.positions.emplace_back(glm::vec3(p));
  asset.base.quads = surface.mesh.quads;
  asset.base.quadSquare = surface.quadSquare;
  return asset;
}

}  // namespace

Asset tripodAsset() {
  return assetFromPolycube(R"({"format": "cubist-polycube", "version": 1,
    "cell_size": 0.5, "origin": [-0.5, -0.5, -0.5], "base_split": 2,
    "cells": [[0,0,0], [1,0,0], [0,1,0], [0,0,1]]})",
                           "tripod.polycube.json");
}

Asset lShapeAsset() {
  const char* json = R"({"format": "cubist-polycube", "version": 1,
    "cell_size": 0.5, "origin": [-0.75, -0.75, -0.25], "base_split": 2,
    "cells": [[0,0,0], [1,0,0], [2,0,0], [0,1,0], [0,2,0]]})";
  return assetFromPolycube(json, "l-shape.polycube.json");
}

void useTemporaryRuntimeDir() {
  static const std::string dir = [] {
    std::string d = (std::filesystem::temp_directory_path() / "cubist-xdg-XXXXXX").string();
    if (!mkdtemp(d.data())) throw std::runtime_error("mkdtemp failed for " + d);
    return d;
  }();
  setenv("XDG_RUNTIME_DIR", dir.c_str(), 1);
}

std::filesystem::path runtimeOutputDir() {
  std::filesystem::path dir = std::filesystem::path(CUBIST_TEST_OUTPUT_DIR) / "runtime";
  std::filesystem::create_directories(dir);
  return dir;
}

std::filesystem::path writeTestAsset(const std::string& fileName, const Asset& asset) {
  std::filesystem::path path = runtimeOutputDir() / fileName;
  writeAsset(path, asset);
  return path;
}

PngPixels readPng(const std::filesystem::path& path) {
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path.string());
  if (!in) throw std::runtime_error("cannot open " + path.string() + ": " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.nchannels != 3 && spec.nchannels != 4)
    throw std::runtime_error(path.string() + ": expected RGB or RGBA, got " + std::to_string(spec.nchannels) +
                             " channels");
  PngPixels image;
  image.width = spec.width;
  image.height = spec.height;
  std::vector<unsigned char> raw(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, raw.data()))
    throw std::runtime_error("cannot read " + path.string() + ": " + in->geterror());
  image.rgba.resize(static_cast<std::size_t>(spec.width) * spec.height * 4, 255);
  for (std::size_t i = 0; i < static_cast<std::size_t>(spec.width) * spec.height; ++i)
    for (int c = 0; c < spec.nchannels; ++c) image.rgba[i * 4 + c] = raw[i * spec.nchannels + c];
  return image;
}

bool xvfbRunAvailable() {
  const std::string xvfbRun = CUBIST_XVFB_RUN;
  return !xvfbRun.empty() && xvfbRun.find("NOTFOUND") == std::string::npos && access(xvfbRun.c_str(), X_OK) == 0;
}

std::vector<std::string> ProcessResult::errLines() const {
  std::vector<std::string> lines;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

namespace {

std::string shellQuote(const std::string& s) {
  std::string quoted;
  quoted.push_back('\'');
  for (char c : s) {
    if (c == '\'')
      quoted.append("'\\''");
    else
      quoted.push_back(c);
  }
  quoted.push_back('\'');
  return quoted;
}

std::string readFile(const std::filesystem::path& path) {
  std::ostringstream text;
  std::ifstream in(path, std::ios::binary);
  text << in.rdbuf();
  return text.str();
}

}  // namespace

ProcessResult runViewer(const std::vector<std::string>& args, bool underXvfb) {
  std::vector<std::string> command;
  if (underXvfb) command = {CUBIST_XVFB_RUN, "-a", "-s", "-screen 0 640x480x24"};
  command.push_back(CUBIST_VIEW_EXE);
  command.insert(command.end(), args.begin(), args.end());
  return runProgram(command);
}

ProcessResult runProgram(const std::vector<std::string>& command) {
  // A private runtime folder per run: the WSI code wants one and warns without it.
  std::string runtimeTemplate = (std::filesystem::temp_directory_path() / "cubist-xdg-XXXXXX").string();
  if (!mkdtemp(runtimeTemplate.data())) throw std::runtime_error("mkdtemp failed for " + runtimeTemplate);
  const std::filesystem::path runtimeDir = runtimeTemplate;

  const std::filesystem::path outPath = runtimeDir / "stdout", errPath = runtimeDir / "stderr";
  std::vector<std::string> words = {"env", "-u", "CUBIST_VALIDATION", "XDG_RUNTIME_DIR=" + runtimeDir.string()};
  words.insert(words.end(), command.begin(), command.end());
  std::string line;
  for (const std::string& w : words) {
    line.append(shellQuote(w));
    line.push_back(' ');
  }
  line.append(">").append(shellQuote(outPath.string())).append(" 2>").append(shellQuote(errPath.string()));

  int status = std::system(line.c_str());
  ProcessResult result;
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = readFile(outPath);
  result.err = readFile(errPath);
  std::filesystem::remove_all(runtimeDir);
  return result;
}

}  // namespace cubist::test
