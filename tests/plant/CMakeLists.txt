semiactive_add_test(full_car_plant_test SOURCES full_car_plant_test.cpp
                    LIBS semiactive_plant semiactive_io semiactive_road)
