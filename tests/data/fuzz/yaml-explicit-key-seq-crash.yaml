 : - ? t:	?ersion: 1
bod
