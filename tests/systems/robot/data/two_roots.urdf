<?xml version="1.0"?>
<robot name="two_roots">
  <link name="base"/>
  <link name="other"/>
</robot>
