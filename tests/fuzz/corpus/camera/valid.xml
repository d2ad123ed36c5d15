<?xml version="1.0"?>
<opencv_storage>
<fx>525.</fx><fy>525.</fy><cx>3.</cx><cy>2.</cy><depth_scale>1000.</depth_scale>
</opencv_storage>
