<?xml version="1.0" ?>
<!DOCTYPE config SYSTEM "http://www.matsim.org/files/dtd/config_v2.dtd">
<!-- SynthTown scoring (work 8:00-16:00, typical durations home 16 h, work 8 h), written by tools/make_synthtown.py -->
<config>
	<module name="network">
		<param name="inputNetworkFile" value="network.xml" />
	</module>
	<module name="plans">
		<param name="inputPlansFile" value="plans.xml" />
	</module>
	<module name="qsim">
		<param name="startTime" value="00:00:00" />
		<param name="endTime" value="24:00:00" />
		<param name="timeStepSize" value="00:01:00" />
		<param name="flowCapacityFactor" value="0.2" />
		<param name="storageCapacityFactor" value="0.2" />
	</module>
	<module name="scoring">
		<parameterset type="scoringParameters">
			<param name="performing" value="+6" />
			<param name="lateArrival" value="-18" />
			<param name="earlyDeparture" value="-0" />
			<param name="waiting" value="-0" />
			<parameterset type="modeParams">
				<param name="mode" value="car" />
				<param name="marginalUtilityOfTraveling_util_hr" value="-6.0" />
			</parameterset>
			<parameterset type="activityParams">
				<param name="activityType" value="h" />
				<param name="priority" value="1" />
				<param name="typicalDuration" value="16:00:00" />
			</parameterset>
			<parameterset type="activityParams">
				<param name="activityType" value="w" />
				<param name="priority" value="1" />
				<param name="typicalDuration" value="08:00:00" />
				<param name="openingTime" value="07:00:00" />
				<param name="latestStartTime" value="08:00:00" />
				<param name="earliestEndTime" value="16:00:00" />
				<param name="closingTime" value="18:00:00" />
			</parameterset>
		</parameterset>
	</module>
</config>
