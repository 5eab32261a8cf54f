<?xml version="1.0"?>
<package format="3">
  <name>kitchen_cabinet_description</name>
  <version>0.1.0</version>
  <description>ajar example: a base cabinet with a door pair</description>
  <maintainer email="ajar@example.org">ajar</maintainer>
  <license>CC0-1.0</license>
</package>
