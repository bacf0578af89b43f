<?xml version="1.0" encoding="UTF-8"?>
<!-- A small Greta FaceLibrary with planted problems for tests/greta (see greta_import_test.cpp):
     'surprise' drives the exclusive AU26 and AU27, 'weird' uses AU99 (not in FACS),
     'joy' appears twice, and 'Smile Left!' needs its name sanitised. -->
<FaceLibrary>
  <expressions>
    <expression name="joy">
      <action name="AU6" intensity="0.6" side="BOTH"/>
      <action name="AU12" intensity="0.8"/>
    </expression>
    <expression name="Smile Left!">
      <action name="AU12" intensity="0.5" side="LEFT"/>
      <action name="au14" intensity="0.25" side="right"/>
    </expression>
    <expression id="surprise">
      <action name="AU1" intensity="0.7"/>
      <action name="AU2" intensity="0.7"/>
      <action name="AU5" intensity="0.6"/>
      <action name="AU26" intensity="0.5"/>
      <action name="AU27" intensity="0.5"/>
    </expression>
    <expression name="weird">
      <action name="AU99"/>
    </expression>
    <expression name="joy">
      <action name="AU12"/>
    </expression>
  </expressions>
</FaceLibrary>
