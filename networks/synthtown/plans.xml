<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE plans SYSTEM "http://www.matsim.org/files/dtd/plans_v4.dtd">
<!-- SynthTown: 50 commuters, written by tools/make_synthtown.py -->
<plans>
<person id="1">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="06:21:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:09:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="2">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="07:54:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:01:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="3">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="06:04:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:02:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="4">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="08:24:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:16:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="5">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="08:06:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:25:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="6">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="06:14:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:51:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="7">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="07:23:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:13:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="8">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="06:40:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:37:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="9">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="08:08:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:56:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="10">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="06:06:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:30:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="11">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="06:48:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:37:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="12">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="07:44:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:57:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="13">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="08:28:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:06:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="14">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="06:28:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:39:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="15">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="08:06:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:02:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="16">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="08:09:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:09:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="17">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="07:23:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:10:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="18">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="08:56:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:25:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="19">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="08:37:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:15:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="20">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="06:50:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:03:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="21">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="06:13:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:10:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="22">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="07:25:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:34:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="23">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="07:49:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:58:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="24">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="06:46:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:13:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="25">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="07:03:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:47:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="26">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="07:26:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:22:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="27">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="07:18:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:44:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="28">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="07:28:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:17:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="29">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="08:57:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:34:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="30">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="08:13:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:49:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="31">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="07:09:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:38:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="32">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="06:30:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:30:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="33">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="08:44:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:59:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="34">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="06:40:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:10:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="35">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="06:20:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:30:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="36">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="07:19:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:44:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="37">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="06:49:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:42:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="38">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="06:50:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:51:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="39">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="06:33:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:15:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="40">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="06:41:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:56:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="41">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="07:54:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:30:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="42">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="07:34:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:14:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="43">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="07:26:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:37:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="44">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="06:18:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:09:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="45">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="08:22:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:48:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="46">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="06:34:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:44:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="47">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="07:03:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:32:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="48">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="07:06:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:07:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="49">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="08:52:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="16:02:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
<person id="50">
	<plan selected="yes">
		<act type="h" x="-15000" y="0" link="1" end_time="08:51:00"/>
		<leg mode="car">
			<route>2 7 12</route>
		</leg>
		<act type="w" x="5000" y="0" link="20" end_time="15:39:00"/>
		<leg mode="car">
			<route>13 14 15 1</route>
		</leg>
		<act type="h" x="-15000" y="0" link="1"/>
	</plan>
</person>
</plans>
