<?xml version="1.0" encoding="UTF-8"?>
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-gtstudio-project">
    <comment>GT Studio project</comment>
    <sub-class-of type="application/json"/>
    <generic-icon name="org.gtstudio.GTStudio"/>
    <glob pattern="*.gtsproj"/>
    <magic priority="60">
      <match type="string" value="gtstudio-project" offset="0:256"/>
    </magic>
  </mime-type>
</mime-info>
