// The viewer's autosave (SPEC section 10), on a simulated clock: written within 10 s of an
// unsaved change and not more often than every 10 s, in the scene's own format beside it,
// removed once the document is clean; offered on opening only when newer than the file.
#include "roadloop/scene/autosave.hpp"
#include "roadloop/scene/io.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace roadloop::scene {
namespace {

namespace fs = std::filesystem;

class AutosaveTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/roadloop-autosave-test-XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  std::string path(const std::string& name) const { return (fs::path(dir_) / name).string(); }
  std::string copyExample(const std::string& name) {
    const std::string to = path(name);
    fs::copy_file(std::string(ROADLOOP_SOURCE_DIR) + "/scenes/" + name, to);
    return to;
  }
  static void setMtime(const std::string& file, long seconds) {
    const fs::file_time_type t = fs::file_time_type::clock::now() + std::chrono::seconds(seconds);
    fs::last_write_time(file, t);
  }
  std::string dir_;
};

TEST(AutosavePath, IsTheHiddenNameBesideTheScene) {
  EXPECT_EQ(autosavePath("/a/b/road.json"), "/a/b/.road.json.autosave");
  EXPECT_EQ(autosavePath("plaza.geojson"), ".plaza.geojson.autosave");
  EXPECT_EQ(autosavePath("dir/x"), "dir/.x.autosave");
  EXPECT_EQ(autosavePath(""), ".roadloop-untitled.json.autosave");
}

TEST_F(AutosaveTest, WritesWithinTenSecondsAndNotMoreOftenThanEveryTen) {
  const std::string scene = copyExample("oval.json");
  const std::string autosave = autosavePath(scene);
  Document doc = Document::load(scene);
  Autosaver saver;
  EXPECT_FALSE(saver.tick(doc, 0.0));  // clean: nothing to keep
  ASSERT_TRUE(doc.moveVertex(0, 0, {120.0, 3.0}));
  EXPECT_FALSE(saver.tick(doc, 100.0));  // the change is new: let a burst settle
  EXPECT_FALSE(fs::exists(autosave));
  ASSERT_TRUE(doc.moveVertex(0, 0, {121.0, 3.0}));
  EXPECT_FALSE(saver.tick(doc, 101.9));
  EXPECT_TRUE(saver.tick(doc, 102.0));  // 2 s after the first unsaved change
  ASSERT_TRUE(fs::exists(autosave));
  EXPECT_EQ(loadAutosave(autosave), doc.scene());
  EXPECT_FALSE(saver.tick(doc, 103.0));  // nothing new
  // A change right after a write waits for the 10 s interval, never longer.
  ASSERT_TRUE(doc.moveVertex(0, 1, {90.0, 40.0}));
  EXPECT_FALSE(saver.tick(doc, 103.0));
  EXPECT_FALSE(saver.tick(doc, 111.9));
  EXPECT_TRUE(saver.tick(doc, 112.0));
  EXPECT_EQ(loadAutosave(autosave).road, doc.scene().road);
  // Saving makes the document clean: the autosave goes.
  doc.save();
  EXPECT_FALSE(saver.tick(doc, 112.5));
  EXPECT_FALSE(fs::exists(autosave));
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(dir_)) left.push_back(entry.path().filename());
  EXPECT_EQ(left, std::vector<std::string>{"oval.json"}) << "only the scene is left";
}

TEST_F(AutosaveTest, UndoBackToTheSavedSceneRemovesIt) {
  const std::string scene = copyExample("oval.json");
  Document doc = Document::load(scene);
  Autosaver saver;
  ASSERT_TRUE(doc.setKeyframeCount(5));
  saver.tick(doc, 0.0);
  ASSERT_TRUE(saver.tick(doc, 5.0));
  ASSERT_TRUE(fs::exists(autosavePath(scene)));
  ASSERT_TRUE(doc.undo());
  saver.tick(doc, 6.0);
  EXPECT_FALSE(fs::exists(autosavePath(scene)));
}

TEST_F(AutosaveTest, KeepsTheScenesFormatAndPermissions) {
  const std::string scene = copyExample("plaza.geojson");
  ASSERT_EQ(::chmod(scene.c_str(), 0600), 0);
  Document doc = Document::load(scene);
  ASSERT_TRUE(doc.setCarsShown(2));  // adds cars: they go to the roadloop member
  Autosaver saver;
  EXPECT_TRUE(saver.writeNow(doc));
  const std::string autosave = autosavePath(scene);
  std::ifstream in(autosave);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("\"type\": \"Feature\""), std::string::npos) << text.substr(0, 200);
  EXPECT_EQ(text.find("roadloop-scene"), std::string::npos);
  const Scene back = loadAutosave(autosave);
  EXPECT_EQ(back, doc.scene());
  struct stat st {};
  ASSERT_EQ(::stat(autosave.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_FALSE(saver.writeNow(doc));  // already written
}

TEST_F(AutosaveTest, OfferedOnlyWhenNewerThanTheFile) {
  const std::string scene = copyExample("oval.json");
  const std::string autosave = autosavePath(scene);
  EXPECT_FALSE(autosaveToOffer(scene));
  Document doc = Document::load(scene);
  ASSERT_TRUE(doc.moveVertex(0, 0, {130.0, 0.0}));
  Autosaver saver;
  ASSERT_TRUE(saver.writeNow(doc));
  setMtime(scene, -60);
  EXPECT_EQ(autosaveToOffer(scene), autosave);
  setMtime(scene, +60);  // the file was saved since (by another program): not offered
  EXPECT_FALSE(autosaveToOffer(scene));
  EXPECT_TRUE(fs::exists(autosave));  // nor deleted
  fs::remove(scene);                  // the file is gone: the autosave is all there is
  EXPECT_EQ(autosaveToOffer(scene), autosave);
}

TEST_F(AutosaveTest, AFailedWriteIsReportedAndTriedAgainLater) {
  const std::string scene = path("missing/oval.json");
  Document doc(loadScene(std::string(ROADLOOP_SOURCE_DIR) + "/scenes/oval.json"), scene);
  ASSERT_TRUE(doc.moveVertex(0, 0, {130.0, 0.0}));
  Autosaver saver;
  saver.tick(doc, 0.0);
  EXPECT_FALSE(saver.tick(doc, 3.0));
  EXPECT_NE(saver.lastError().find("cannot write"), std::string::npos) << saver.lastError();
  fs::create_directories(path("missing"));
  EXPECT_FALSE(saver.tick(doc, 12.9));  // not before the interval
  EXPECT_TRUE(saver.tick(doc, 13.0));
  EXPECT_TRUE(saver.lastError().empty());
  EXPECT_TRUE(fs::exists(autosavePath(scene)));
}

}  // namespace
}  // namespace roadloop::scene
