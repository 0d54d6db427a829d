// cubist-bake: mesh + polycube (+ strokes) -> .cubist asset + report.json.
// (Being assembled; the stages land in baker/src as they are written.)
#include <cstdio>
int main() {
  std::fprintf(stderr, "cubist-bake: not assembled yet\n");
  return 1;
}
