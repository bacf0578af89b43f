<FaceLibrary>
  <expression name="anger">
    <action name="AU4" intensity="1.5"/>
    <action name="AU7" side="UP"/>
    <action name="smile"/>
  </expression>
  <expression>
    <action name="AU1"/>
  </expression>
</FaceLibrary>
