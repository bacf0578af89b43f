<?xml version="1.0"?>
<FaceLibrary>
  <expression name="joy">
    <action name="AU6" intensity="0.6">
  </expression>
</FaceLibrary>
