<?xml version="1.0" encoding="UTF-8"?>
<!-- shared-mime-info types of the files Synergy Studio opens (installed to
     /usr/share/mime/packages/; the desktop entry's MimeType names them). Scenarios are plain
     *.json files and keep the JSON type: `synergy-studio SCENARIO.json` opens them. -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-synergy-model">
    <comment>Synergy Studio model</comment>
    <sub-class-of type="application/json"/>
    <generic-icon name="application-x-generic"/>
    <glob pattern="*.synergy.json" weight="60"/>
  </mime-type>
  <mime-type type="text/x-bvh">
    <comment>Biovision Hierarchy motion capture</comment>
    <acronym>BVH</acronym>
    <expanded-acronym>Biovision Hierarchy</expanded-acronym>
    <sub-class-of type="text/plain"/>
    <glob pattern="*.bvh"/>
    <magic priority="50">
      <match type="string" value="HIERARCHY" offset="0"/>
    </magic>
  </mime-type>
</mime-info>
