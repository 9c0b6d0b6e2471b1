<robot name="r">
  <link name="a&#10;b"/>
  <link name="a&#10;b"/>
</robot>
