<?xml version="1.0"?>
<!DOCTYPE robot [
  <!ENTITY ext SYSTEM "/etc/passwd">
]>
<robot name="r">
<link name="a">&ext;</link>
</robot>
