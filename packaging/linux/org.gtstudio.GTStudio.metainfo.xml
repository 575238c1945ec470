<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>org.gtstudio.GTStudio</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>LicenseRef-proprietary</project_license>
  <name>GT Studio</name>
  <summary>Inspect detections and correct the ground truth of RGB-D datasets</summary>
  <description>
    <p>
      GT Studio opens tabletop RGB-D object-instance datasets (Willow and Challenge, BOP,
      folders of PCD clouds), runs its instance detector in the background and overlays the
      hypotheses and the posed object meshes on the cloud and the image.
    </p>
    <p>
      Its users correct the ground truth, above all which objects are visible, partly occluded
      or fully occluded, with undo and autosave, and export corrected datasets as Willow,
      Willow-Vis, Willow-20 and BOP with a summary of every change.
    </p>
    <p>
      The gtstudio-cli command runs the same work in batch: generating datasets, visibility,
      detection, evaluation and export, sharded over many machines.
    </p>
  </description>
  <launchable type="desktop-id">org.gtstudio.GTStudio.desktop</launchable>
  <provides>
    <binary>gtstudio</binary>
    <binary>gtstudio-cli</binary>
    <mediatype>application/x-gtstudio-project</mediatype>
  </provides>
  <categories>
    <category>Science</category>
    <category>DataVisualization</category>
  </categories>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="@PROJECT_VERSION@" date="2026-12-24"/>
  </releases>
</component>
