<!-- Scenery at known places (tests/evaluation/pipeline/scenery_render_test.cpp):
     house: a 12 m building right of the road, its west wall at x = 60 m facing the ego (y -20..-8);
     tower: param height 20 beats its attribute 15 (behind the ego);
     shed:  a building without height: the default 8 m (behind the ego);
     house#1: the house's outline again as a 6 m shop.mall (OSM does this): not drawn twice;
     lawn:  a flat type, not drawn;
     lamp:  a POI left of the road at (45, 6), 4 m tall. -->
<additional>
    <poly id="house" type="building" color="180,60,60" fill="1" height="12" shape="60,-8 72,-8 72,-20 60,-20 60,-8"/>
    <poly id="house#1" type="shop.mall" color="180,60,180" fill="1" shape="60,-8 72,-8 72,-20 60,-20 60,-8"/>
    <poly id="tower" type="building.yes" color="180,60,60" fill="1" height="15" shape="-60,10 -50,10 -50,20 -60,20">
        <param key="height" value="20"/>
    </poly>
    <poly id="shed" type="building.shed" color="180,60,60" fill="1" shape="-40,-30 -30,-30 -30,-20 -40,-20"/>
    <poly id="lawn" type="landuse.grass" color="60,180,60" fill="1" layer="-1" shape="80,-30 120,-30 120,-10 80,-10"/>
    <poi id="lamp" type="street_lamp" color="255,255,0" x="45" y="6" height="4"/>
</additional>
