// Kit-bashing recipes refused before any map is made: the file's own checks (parseKitbashRecipe)
// and those against the parts' polycubes and the placed cells' union (assembleKitbash), each a
// one-line message naming the part and the cell. The parts are the content's spot and bunny-small.
#include <gtest/gtest.h>

#include <string>

#include "cubist/baker/kitbash/kitbash.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

const std::filesystem::path kRecipe = std::filesystem::path(CUBIST_CONTENT_DIR) / "test.kitbash.json";

// The content example with the ears part's fields replaced by `ears` (JSON members).
std::string recipe(const std::string& ears, const std::string& spot = "\"cells\": \"all\"", const std::string& top = "") {
  return R"({"format": "cubist-kitbash", "version": 1, )" + top + R"( "parts": [
    {"name": "spot", "mesh": "meshes/spot.obj", "polycube": "spot.polycube.json", "strokes": "spot.strokes.json", )" +
         spot + R"(},
    {"name": "ears", "mesh": "meshes/bunny-small.off", "polycube": "bunny-small.polycube.json",
     "strokes": "bunny-small.strokes.json")" + (ears.empty() ? "" : ", " + ears) + "}]}";
}

const std::string kEarCells = R"("boxes": [[[0, 7, 0], [7, 7, 5]]])";  // the two ears, without the bar below
const std::string kTurn = R"("rotation": [[0, 0, -1], [0, 1, 0], [1, 0, 0]])";

// The message of the InputError that `f` throws ("" when none).
template <typename F> std::string refusal(F&& f) {
  try {
    f();
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

std::string parseRefusal(const std::string& text) {
  return refusal([&] { parseKitbashRecipe(text, kRecipe); });
}

std::string assemblyRefusal(const std::string& text) {
  return refusal([&] {
    WarningSink warnings;
    assembleKitbash(parseKitbashRecipe(text, kRecipe), BakeSettings{}, KitbashOptions{}, warnings);
  });
}

void expectOneLine(const std::string& message, const std::string& part, const std::string& what) {
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_NE(message.find(kRecipe.string()), std::string::npos) << message;
  EXPECT_NE(message.find(part), std::string::npos) << message;
  EXPECT_NE(message.find(what), std::string::npos) << message;
}

TEST(KitbashRecipe, ReadsTheContentExample) {
  const KitbashRecipe r = readKitbashRecipe(std::filesystem::path(CUBIST_CONTENT_DIR) / "spot-bunny-ears.kitbash.json");
  ASSERT_EQ(r.parts.size(), 2u);
  EXPECT_TRUE(r.parts[0].allCells);
  EXPECT_EQ(r.parts[1].name, "ears");
  EXPECT_EQ(r.parts[1].boxes.size(), 1u);
  EXPECT_EQ(r.parts[1].placement.apply(glm::ivec3(1, 0, 0)), glm::ivec3(5, 7, 2));  // +x goes to +z
  EXPECT_EQ(r.parts[1].placement.unrotate(r.parts[1].placement.rotate(glm::ivec3(1, 2, 3))), glm::ivec3(1, 2, 3));
  EXPECT_EQ(r.parts[1].mesh, std::filesystem::path(CUBIST_CONTENT_DIR) / "meshes/bunny-small.off");
  EXPECT_EQ(r.meshLevels, 3);
}

TEST(KitbashRecipe, RefusesARotationThatIsNotAQuarterTurn) {
  expectOneLine(parseRefusal(recipe(kEarCells + R"(, "rotation": [[0.7, 0.7, 0], [-0.7, 0.7, 0], [0, 0, 1]])")),
                "part 2 ('ears')", "is not a quarter turn");
  expectOneLine(parseRefusal(recipe(kEarCells + R"(, "rotation": [[1, 1, 0], [0, 1, 0], [0, 0, 1]])")),
                "part 2 ('ears')", "is not a quarter turn");
  expectOneLine(parseRefusal(recipe(kEarCells + R"(, "rotation": [[-1, 0, 0], [0, 1, 0], [0, 0, 1]])")),
                "part 2 ('ears')", "is a reflection");
}

TEST(KitbashRecipe, RefusesAScaleThatIsNotAnInteger) {
  expectOneLine(parseRefusal(recipe(kEarCells + R"(, "scale": 1.5)")), "part 2 ('ears')", "'scale' 1.5 is not an integer");
  expectOneLine(parseRefusal(recipe(kEarCells + R"(, "scale": 0)")), "part 2 ('ears')", "'scale' 0 is not an integer");
}

TEST(KitbashRecipe, RefusesAPartWithNoCells) {
  expectOneLine(parseRefusal(recipe(R"("cells": [])")), "part 2 ('ears')", "keeps no cells");
  expectOneLine(parseRefusal(recipe("")), "part 2 ('ears')", "keeps no cells");
}

TEST(KitbashRecipe, RefusesCellsNotInTheSourcePolycube) {
  expectOneLine(assemblyRefusal(recipe(R"("cells": [[1, 6, 2], [9, 9, 9]])")), "part 'ears'",
                "cell [9,9,9] is not in bunny-small.polycube.json");
  expectOneLine(assemblyRefusal(recipe(R"("boxes": [[[20, 20, 20], [21, 21, 21]]])")), "part 'ears'",
                "holds no cell of bunny-small.polycube.json");
}

TEST(KitbashRecipe, RefusesOverlappingCells) {
  // One cell lower than the example: the ears sink into spot's head.
  const std::string message = assemblyRefusal(recipe(kEarCells + ", " + kTurn + R"(, "translation": [5, 6, 1])"));
  expectOneLine(message, "part 'ears' cell [", "overlaps part 'spot' cell [");
}

TEST(KitbashRecipe, RefusesPartsThatTouchOnlyAlongAnEdge) {
  // Beside spot's head and one cell up: an ear meets the head's top edge (and corners) only.
  const std::string message = assemblyRefusal(recipe(kEarCells + ", " + kTurn + R"(, "translation": [9, 7, 1])"));
  expectOneLine(message, "part 'spot' cell [5,13,", "touches part 'ears' cell [");
  EXPECT_NE(message.find("only along a"), std::string::npos) << message;
}

TEST(KitbashRecipe, RefusesACutFaceThatNoPartCovers) {
  // Spot without the top layer of its head: the layer below's top faces are cut, and the ears
  // cover only three of them.
  const std::string message = assemblyRefusal(
      recipe(kEarCells + ", " + kTurn + R"(, "translation": [5, 6, 1])", R"("boxes": [[[-100, -100, -100], [100, 12, 100]]])"));
  expectOneLine(message, "part 'spot' cell [", "is cut (cell [");
}

TEST(KitbashRecipe, RefusesAnUnexpectedGenus) {
  const std::string message =
      assemblyRefusal(recipe(kEarCells + ", " + kTurn + R"(, "translation": [5, 7, 1])", "\"cells\": \"all\"", R"("genus": 1,)"));
  expectOneLine(message, "the placed parts' polycube", "has genus 0, not 1");
}

TEST(KitbashRecipe, RefusesAPlacementThatLeavesTwoPieces) {
  const std::string message = assemblyRefusal(recipe(kEarCells + R"(, "translation": [40, 40, 40])"));
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_NE(message.find("the placed parts' polycube"), std::string::npos) << message;
}

}  // namespace
}  // namespace cubist
